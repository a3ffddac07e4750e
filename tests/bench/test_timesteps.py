#!/usr/bin/python3
"""bench/timesteps at its smallest: every run reports its bins, individual
steps (turbulence from the global run's checkpoint) never take more updates
than global ones, and the report has its tables."""
import csv
import os
import shutil
import subprocess
import sys


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def main():
    script, bindir, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    subprocess.run(["/usr/bin/python3", script, "--smoke", "--apps", "--bin", bindir, "--out",
                    work],
                   check=True)
    rows = list(csv.DictReader(open(os.path.join(work, "timesteps.csv"))))
    if [r["case"] for r in rows] != ["turbulence", "turbulence", "sedov"]:
        fail(f"runs {[r['case'] for r in rows]}")
    for r in rows:
        if sum(int(c) for c in r["histogram"].split()) != int(r["particles"]):
            fail(f"{r['case']}: the bins do not hold every particle: {r['histogram']}")
        if float(r["updates_global"]) != int(r["particles"]) * int(r["steps"]):
            fail(f"{r['case']}: global updates {r['updates_global']} != N x steps")
        if not 1.0 <= float(r["update_ratio"]) <= 2 ** 30:
            fail(f"{r['case']}: update ratio {r['update_ratio']}")
    # Every run also ran with individual steps: fewer or as many updates (the
    # turbulence at 8^3 may spread little), each particle in one level.
    for r in rows:
        if not 0 < float(r["individual_updates"]) <= float(r["updates_global"]):
            fail(f"{r['case']}: {r['individual_updates']} updates with individual steps, "
                 f"{r['updates_global']} with global ones")
        if sum(int(c) for c in r["occupancy"].split()) != int(r["particles"]):
            fail(f"{r['case']}: the levels do not hold every particle: {r['occupancy']}")
    # The blast has the widest spread of steps: hot shocked gas beside cold.
    if float(rows[2]["update_ratio"]) < 1.5:
        fail(f"sedov: individual steps would save only {rows[2]['update_ratio']}x")
    # ... and with individual steps it takes fewer updates than with global ones.
    if not 0 < float(rows[2]["individual_updates"]) < float(rows[2]["updates_global"]):
        fail(f"sedov: {rows[2]['individual_updates']} updates with individual steps, "
             f"{rows[2]['updates_global']} with global ones")
    md = open(os.path.join(work, "timesteps.md")).read()
    for text in ("| run | particles |", "fewer updates", "Phantom on this machine",
                 "## With individual timesteps", "## Each app's default", "| sod | 900 |",
                 "## A substep's cost against its active particles", "barrier/"):
        if text not in md:
            fail(f"timesteps.md lacks '{text}'")
    if not os.path.getsize(os.path.join(work, "timestep_bins.png")) > 0:
        fail("timestep_bins.png is empty")
    print("timesteps script: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
