#!/usr/bin/python3
"""bench/stability-map on its smoke grid (constant viscosity; tp13 with cleaning
at beta 1 and 1e-3; Mach 2 and 10; the pairing axis' cubic and Wendland C4 at
hfact 1.5): the CSV, the maps and the report exist, every cell has a verdict,
the Mach 2 hydro tube is stable with a small L1, the cubic pairs and the
Wendland C4 holds, and a rerun reuses every run.

    test_stability_map.py SCRIPT BINDIR OUTDIR
"""

import csv
import os
import shutil
import subprocess

from script_checks import ScriptChecks

checks = ScriptChecks("stability_map_script")
script, bindir, outdir, check = checks.script, checks.bindir, checks.outdir, checks.check
run = checks.run_smoke

shutil.rmtree(outdir, ignore_errors=True)
first = run()
print(first.stdout[-3000:], first.stderr[-2000:])
check(first.returncode == 0, f"smoke map exit {first.returncode}")
with open(os.path.join(outdir, "map.csv")) as f:
    rows = list(csv.DictReader(f))
check(len(rows) == 2 + 4, f"2 hydro and 4 MHD cells (got {len(rows)})")
check(all(r["verdict"] in ("stable", "degraded", "failed") for r in rows), "every cell has a verdict")
hydro2 = [r for r in rows if r["scheme"] == "hydro-visc-const" and r["mach"] == "2"]
# A Mach 2 tube with constant alpha = 1 is the easy case: every check passes,
# and its L1(rho) / rho2 sits well inside the 0.1 bound (the full map: 0.01-0.02).
check(len(hydro2) == 1 and hydro2[0]["verdict"] == "stable", "hydro Mach 2 stable")
check(hydro2 and float(hydro2[0]["l1"]) < 0.05, "hydro Mach 2 L1 below 0.05")
for scheme in ("hydro-visc-const", "mhd-tp13-clean"):
    png = os.path.join(outdir, f"stability_map_{scheme}.png")
    check(os.path.exists(png) and os.path.getsize(png) > 5000, f"{png} written")
# The pairing axis, one cell on each side of the edge: the cubic at hfact 1.5
# (113 neighbours) pairs and stays paired (Dehnen & Aly 2012: beyond about
# 60), the Wendland C4 at the same hfact holds.
with open(os.path.join(outdir, "pairing_map.csv")) as f:
    pairs = {r["kernel"]: r for r in csv.DictReader(f)}
check(set(pairs) == {"cubic", "wendland-c4"}, f"two pairing cells (got {sorted(pairs)})")
if "cubic" in pairs:
    c = pairs["cubic"]
    check(c["verdict"] == "paired" and float(c["paired_end"]) > 0.1
          and float(c["paired_late_share"]) >= 0.9,
          f"cubic hfact 1.5 paired persistently ({c['verdict']}, {c['paired_end']})")
if "wendland-c4" in pairs:
    w = pairs["wendland-c4"]
    check(w["verdict"] == "stable" and float(w["paired_peak"]) <= 0.01,
          f"Wendland C4 hfact 1.5 stable ({w['verdict']}, peak {w['paired_peak']})")
# The field-strength axis, tp13 with cleaning: at beta 1 both hold; at beta
# 0.02 (magnetic pressure 50x the gas pressure) the uncorrected scheme clumps
# (Phillips & Monaghan 1985: beta < 1) and the Borve correction holds.
with open(os.path.join(outdir, "field_map.csv")) as f:
    field = {(r["tensile"], float(r["beta"])): r for r in csv.DictReader(f)}
check(len(field) == 4, f"four field cells (got {len(field)})")
for (tensile, beta), want in [(("True", 1.0), "stable"), (("False", 1.0), "stable"),
                              (("True", 0.02), "stable"), (("False", 0.02), "clumped")]:
    c = field.get((tensile, beta))
    check(c is not None and c["verdict"] == want,
          f"field tensile {tensile} beta {beta:g}: {c and c['verdict']} (want {want})")
check(os.path.exists(os.path.join(outdir, "stability_map_field_tp13.png")), "field map drawn")
png = os.path.join(outdir, "stability_map_pairing.png")
check(os.path.exists(png) and os.path.getsize(png) > 5000, f"{png} written")
md = open(os.path.join(outdir, "stability_map.md")).read()
check("## Pairing" in md and "Dehnen & Aly" in md, "report has the pairing axis and its comparison")
check("## Field strength" in md and "Phillips & Monaghan" in md, "report has the field axis")
check("Reading the map" in md and "app wall time" in md, "report has its reading notes and app time")

stamps = {r: os.path.getmtime(os.path.join(outdir, "runs", r, "summary.json"))
          for r in os.listdir(os.path.join(outdir, "runs"))}
second = run()
check(second.returncode == 0, "rerun exit 0")
check(all(os.path.getmtime(os.path.join(outdir, "runs", r, "summary.json")) == t
          for r, t in stamps.items()), "a rerun reuses every run")

bad = subprocess.run(["/usr/bin/python3", script, "--bin", "/nonexistent", "--out", outdir],
                     capture_output=True, text=True)
check(bad.returncode != 0 and "sph-shock-tube not found" in (bad.stderr + bad.stdout),
      "a missing binary is named")

checks.finish()
