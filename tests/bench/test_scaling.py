#!/usr/bin/python3
"""bench/scaling at its smoke size (16^3, 2 steps, 1 and 2 threads) writes its
CSV with every column the report reads, both PNGs and the report's tables.

usage: test_scaling.py SCRIPT BINDIR WORKDIR
"""
import csv
import os
import shutil
import subprocess
import sys

COLUMNS = ["mode", "case", "n", "threads", "schedule", "particles", "us_per_particle_step",
           "graph_wall_s", "outside_graph_s", "work_s", "graph_span_s", "barrier_span_s",
           "bound_graph", "bound_barrier", "speedup", "efficiency", "barrier_over_graph"]


def fail(why):
    print(f"FAIL: {why}")
    sys.exit(1)


def main():
    script, bindir, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    out, report = os.path.join(work, "out"), os.path.join(work, "report")
    subprocess.run(["/usr/bin/python3", script, "--smoke", "--bin", bindir, "--out", out,
                    "--report", report], check=True)
    rows = list(csv.DictReader(open(os.path.join(out, "scaling.csv"))))
    missing = [c for c in COLUMNS if c not in rows[0]]
    if missing:
        fail(f"scaling.csv lacks {missing}")
    # 2 cases x 2 thread counts x 2 schedules, strong and weak.
    if len(rows) != 16 or {r["mode"] for r in rows} != {"strong", "weak"}:
        fail(f"{len(rows)} rows, modes {sorted({r['mode'] for r in rows})}")
    for r in rows:
        work, g, b = (float(r[k]) for k in ("work_s", "graph_span_s", "barrier_span_s"))
        if not 0 < g <= b < work:
            fail(f"spans out of order in {r['case']} {r['threads']} {r['schedule']}: "
                 f"work {work}, graph span {g}, barrier span {b}")
        if r["threads"] == "1" and abs(float(r["speedup"]) - 1) > 1e-12:
            fail("speedup at 1 thread is not 1")
        # The replayed schedules are greedy: Graham's bound, per schedule and P.
        for p in (1, 2, 4, 8, 16, 32, 64):
            for sched, span in (("graph", g), ("barrier", b)):
                t = float(r[f"replay_{sched}_{p}_s"])
                slack = 1e-9 * work
                if not max(work / p, span) - slack <= t <= work / p + span + slack:
                    fail(f"replay_{sched}_{p}_s = {t} outside Graham's bound "
                         f"[{max(work / p, span)}, {work / p + span}] in {r['case']} "
                         f"{r['threads']} {r['schedule']}")
    weak = {r["threads"]: int(r["particles"]) for r in rows if r["mode"] == "weak"}
    if weak.get("2") != 2 * weak.get("1", 0):
        fail(f"weak scaling does not double the particles with the threads: {weak}")
    for folder in (out, report):
        for name in ("scaling.md", "scaling_strong.png", "scaling_weak.png",
                     "scaling_replay.png"):
            path = os.path.join(folder, name)
            if not os.path.getsize(path) > 0:
                fail(f"{path} is empty")
    md = open(os.path.join(report, "scaling.md")).read()
    for heading in ("## Strong scaling", "## What the graph buys", "## Weak scaling",
                    "## Beyond this machine: the schedule replayed", "| P = 64 graph / barrier",
                    "work/span graph", "barrier / graph", "Machine:"):
        if heading not in md:
            fail(f"scaling.md lacks '{heading}'")
    print("scaling script: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
