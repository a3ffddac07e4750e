#!/usr/bin/python3
"""bench/stability-map on its smoke grid, one cell either side of each axis'
edge: the shock map (constant viscosity; tp13 with cleaning at beta 1 and
1e-3; Mach 2 and 10), the pairing axis (cubic and Wendland C4 at hfact 1.5),
the field axis (blast and Orszag-Tang, with and without the Borve correction),
the timestep axis (Sedov at C 0.3 and 1) and the decades axis (4 and 14, with
and without cleaning): the CSVs, maps and report exist, every verdict is the
one physics says, and a rerun reuses every run.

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
png = os.path.join(outdir, "stability_map_shock.png")
check(os.path.exists(png) and os.path.getsize(png) > 5000, f"{png} written")
# The collapse floor is 0.1 of a spacing: the Mach 10 slab's close approach at
# the front (0.16-0.35) is not a collapse, so every smoke shock cell holds.
check(all(r["verdict"] == "stable" for r in rows), "every smoke shock cell stable")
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
# The field-strength axis, tp13 with cleaning. The MHD blast: at beta 1 both
# hold; at beta 2e-4 (magnetic pressure 5,000x the gas pressure) the scheme
# without the correction clumps (Phillips & Monaghan 1985: beta < 1): a lasting
# paired share and a collapsed pair; the Borve correction holds. The
# Orszag-Tang vortex: at beta 100 both hold; at beta 0.01 the uncorrected one
# clumps, and the corrected one is not clumped (it degrades: the energy error).
with open(os.path.join(outdir, "field_map.csv")) as f:
    field = {(r["problem"], r["tensile"], float(r["beta"])): r for r in csv.DictReader(f)}
check(len(field) == 8, f"eight field cells (got {len(field)})")
for key, want in [(("blast", "True", 1.0), "stable"), (("blast", "False", 1.0), "stable"),
                  (("blast", "True", 2e-4), "stable"), (("blast", "False", 2e-4), "clumped"),
                  (("ot", "True", 100.0), "stable"), (("ot", "False", 100.0), "stable"),
                  (("ot", "False", 0.01), "clumped")]:
    c = field.get(key)
    check(c is not None and c["verdict"] == want,
          f"field {key}: {c and c['verdict']} (want {want})")
c = field.get(("ot", "True", 0.01))
check(c is not None and c["verdict"] != "clumped" and float(c["min_separation"]) > 0.1,
      f"Orszag-Tang with the correction at beta 0.01 does not collapse ({c and c['verdict']})")
for prob in ("blast", "ot"):
    check(os.path.exists(os.path.join(outdir, f"stability_map_field_{prob}.png")),
          f"field map {prob} drawn")
# The timestep axis, Sedov at Mach 1000 with constant viscosity and
# conduction: C = 0.3 (the default Courant factor) holds; at C = 1 the first
# step conducts more heat out of the blast's hot particles than they hold, and
# the run stops (a non-finite sound speed) rather than going on.
with open(os.path.join(outdir, "timestep_map.csv")) as f:
    steps = {float(r["factor"]): r for r in csv.DictReader(f)}
check(set(steps) == {0.3, 1.0}, f"two timestep cells (got {sorted(steps)})")
check(steps.get(0.3, {}).get("verdict") == "stable", "Sedov at C = 0.3 stable")
check(steps.get(1.0, {}).get("verdict") == "failed"
      and "sound_speed" in steps.get(1.0, {}).get("why", ""),
      f"Sedov at C = 1 stops on a non-finite sound speed ({steps.get(1.0)})")
check(os.path.exists(os.path.join(outdir, "stability_map_timestep_sedov.png")),
      "timestep map drawn")
# The decades axis, tp13: without cleaning the field keeps one relative error
# across 14 decades (the ideal induction equation is linear in B); with
# cleaning the weakest decades' error exceeds their field (cleaning moves an
# absolute div B error into them); at 4 decades both hold.
with open(os.path.join(outdir, "decades_map.csv")) as f:
    dec = {(r["cleaning"], float(r["decades"])): r for r in csv.DictReader(f)}
check(len(dec) == 4, f"four decades cells (got {len(dec)})")
for key, want in [(("no cleaning", 4.0), "stable"), (("no cleaning", 14.0), "stable"),
                  (("cleaning, c_h = v_fast", 4.0), "stable"),
                  (("cleaning, c_h = v_fast", 14.0), "lost")]:
    c = dec.get(key)
    check(c is not None and c["verdict"] == want, f"decades {key}: {c and c['verdict']} "
          f"(want {want})")
check(dec.get(("no cleaning", 14.0)) is not None
      and float(dec[("no cleaning", 14.0)]["spread"]) < 2, "no cleaning: scale free")
png = os.path.join(outdir, "stability_map_picture_blast.png")
check(os.path.exists(png) and os.path.getsize(png) > 5000, "the blast's edge picture drawn")
png = os.path.join(outdir, "stability_map_pairing.png")
check(os.path.exists(png) and os.path.getsize(png) > 5000, f"{png} written")
md = open(os.path.join(outdir, "stability_map.md")).read()
check("## Pairing" in md and "Dehnen & Aly" in md, "report has the pairing axis and its comparison")
check("## Field strength" in md and "Phillips & Monaghan" in md, "report has the field axis")
check("## Mach number and timestep" in md and "## Dynamic range" in md
      and "## Either side" in md, "report has the timestep, decades and pictures sections")
check("What the shock map says" in md and "app wall time" in md,
      "report has its reading notes and app time")

stamps = {r: os.path.getmtime(os.path.join(outdir, "runs", r, "summary.json"))
          for r in os.listdir(os.path.join(outdir, "runs"))}
check(len(stamps) == len(rows) + len(pairs) + len(field) + len(steps) + len(dec),
      f"one run folder per cell ({len(stamps)})")
second = run()
check(second.returncode == 0, "rerun exit 0")
check(all(os.path.getmtime(os.path.join(outdir, "runs", r, "summary.json")) == t
          for r, t in stamps.items()), "a rerun reuses every run")

bad = subprocess.run(["/usr/bin/python3", script, "--bin", "/nonexistent", "--out", outdir],
                     capture_output=True, text=True)
check(bad.returncode != 0 and "not found" in (bad.stderr + bad.stdout),
      "a missing binary is named")
axes = subprocess.run(["/usr/bin/python3", script, "--axes", "shock,nonsense", "--out", outdir],
                      capture_output=True, text=True)
check(axes.returncode != 0 and "unknown axis nonsense" in (axes.stderr + axes.stdout),
      "an unknown axis is named")

checks.finish()
