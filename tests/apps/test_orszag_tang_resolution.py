#!/usr/bin/python3
"""scripts/orszag_tang_resolution.py on synthetic runs with known answers:
const runs at 64, 128 and 256 whose E_mag(0.5) rises by 0.004 per doubling,
a tp13 run at 128 halfway between const 128 and 256 (N_eff = 128 sqrt 2 =
181, linear in ln N) and one above const 256 ("> 256"); E_mag between two
rows is interpolated in time; the figure is written; a folder that is not an
Orszag-Tang run is named.

    /usr/bin/python3 tests/apps/test_orszag_tang_resolution.py

Exits 0 on success, 1 on failure, 77 (ctest's skip code) without numpy.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

try:
    import numpy  # noqa: F401
except ImportError as e:
    print(f"test_orszag_tang_resolution: SKIP ({e})", file=sys.stderr)
    sys.exit(77)

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCRIPT = os.path.join(ROOT, "scripts", "orszag_tang_resolution.py")
failures = []


def check(ok, message):
    print(f"test_orszag_tang_resolution: {'ok  ' if ok else 'FAIL'} {message}")
    if not ok:
        failures.append(message)


def run_folder(folder, n, switch, emag_half, app="sph-orszag-tang"):
    """E_mag(t) = 2 emag_half t, rows every 0.03 (none at t = 0.5 itself)."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "energy.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "magnetic"])
        for k in range(35):
            w.writerow([0.03 * k, 2 * emag_half * 0.03 * k])
    json.dump({"app": app, "parameters": {"n": str(n), "resistivity-switch": switch,
                                          "t-end": "1"}, "wall_seconds": 10.0, "threads": 2},
              open(os.path.join(folder, "summary.json"), "w"))
    return folder


def main():
    with tempfile.TemporaryDirectory() as work:
        runs = [run_folder(f"{work}/const{n}", n, "const", 0.05 + 0.004 * math.log2(n / 64))
                for n in (64, 128, 256)]
        runs.append(run_folder(f"{work}/tp128", 128, "tp13", 0.056))
        runs.append(run_folder(f"{work}/tp256", 256, "tp13", 0.060))
        table, png = f"{work}/table.md", f"{work}/emag.png"
        run = subprocess.run([sys.executable, SCRIPT, *runs, "--times", "0.5", "--table", table,
                              "--output", png], capture_output=True, text=True)
        check(run.returncode == 0, f"exit {run.returncode}: {run.stderr[-300:]}")
        rows = {}
        for line in open(table) if run.returncode == 0 else []:
            cells = [c.strip() for c in line.split("|")[1:-1]]
            if cells and cells[0] == "0.5":
                rows[(cells[1], cells[2])] = cells
        check(len(rows) == 5, f"five rows at t = 0.5 ({len(rows)})")
        if ("tp13", "128^2") in rows:
            r = rows[("tp13", "128^2")]
            check(abs(float(r[3]) - 0.056) < 1e-6, f"E_mag(0.5) interpolated in time ({r[3]})")
            check(abs(float(r[4]) - 128 * math.sqrt(2)) < 1.0, f"N_eff {r[4]} is 128 sqrt 2")
        if ("tp13", "256^2") in rows:
            check(rows[("tp13", "256^2")][4] == "> 256",
                  f"beyond the const runs: {rows[('tp13', '256^2')][4]}")
        if ("const", "128^2") in rows:
            check(abs(float(rows[("const", "128^2")][4]) - 128) < 0.5, "const 128 is N_eff 128")
        check(os.path.exists(png) and os.path.getsize(png) > 5000, "the figure is written")
        other = run_folder(f"{work}/sod", 64, "const", 0.05, app="sph-sod")
        bad = subprocess.run([sys.executable, SCRIPT, other], capture_output=True, text=True)
        check(bad.returncode != 0 and "not an sph-orszag-tang run" in bad.stderr,
              "another app's run is refused")
    if failures:
        print(f"test_orszag_tang_resolution: {len(failures)} check(s) failed", file=sys.stderr)
        return 1
    print("test_orszag_tang_resolution: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
