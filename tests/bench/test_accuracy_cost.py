#!/usr/bin/python3
"""bench/accuracy-cost: the smoke matrix end to end, then its reading-off helpers.

    test_accuracy_cost.py SCRIPT BINDIR OUTDIR
"""

import csv
import importlib.machinery
import importlib.util
import json
import math
import os
import shutil
import subprocess

from script_checks import ScriptChecks

checks = ScriptChecks("accuracy_cost_script")
script, bindir, outdir, check = checks.script, checks.bindir, checks.outdir, checks.check
run = checks.run_smoke


def load_module(path):
    loader = importlib.machinery.SourceFileLoader("accuracy_cost", path)
    spec = importlib.util.spec_from_loader("accuracy_cost", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


# ---- end to end ----
shutil.rmtree(outdir, ignore_errors=True)
first = run()
print(first.stdout[-2000:], first.stderr[-2000:])
check(first.returncode == 0, f"smoke matrix exit {first.returncode}")

with open(os.path.join(outdir, "runs.csv")) as f:
    rows = list(csv.DictReader(f))
for col in ("problem", "scheme", "resolution", "measure", "error", "wall_seconds", "cpu_seconds",
            "steps", "particles", "threads", "jobs", "cpu_model", "cores", "commit",
            "stage_density_seconds", "stage_forces_seconds"):
    check(col in rows[0], f"runs.csv has column {col}")
problems = {r["problem"] for r in rows}
check(problems == {"sod", "brio-wu", "alfven", "orszag-tang", "kelvin-helmholtz", "sedov",
                   "turbulence"},
      f"every problem measured: {sorted(problems)}")
for r in rows:
    check(float(r["wall_seconds"]) > 0 and float(r["cpu_seconds"]) > 0 and int(r["steps"]) > 0,
          f"{r['problem']} {r['scheme']} {r['resolution']}: positive wall, CPU and steps")
    check(r["jobs"] == "2" and r["threads"] == str(max(1, (os.cpu_count() or 1) // 2)),
          f"jobs and threads recorded ({r['jobs']}, {r['threads']})")


def error(problem, scheme, n, measure_part=""):
    hits = [float(r["error"]) for r in rows if r["problem"] == problem and r["scheme"] == scheme
            and int(r["resolution"]) == n and measure_part in r["measure"]]
    check(len(hits) == 1, f"one {problem} {scheme} n={n} '{measure_part}' row (got {len(hits)})")
    return hits[0] if hits else float("nan")


# Errors against an exact or analytic reference fall with resolution (first
# order at a shock: doubling n must cut L1 by well over a quarter).
for problem, scheme, lo, hi, part in [("sod", "const/const", 64, 128, ""),
                                      ("brio-wu", "const", 64, 128, ""),
                                      ("alfven", "const", 8, 16, "1 period")]:
    e_lo, e_hi = error(problem, scheme, lo, part), error(problem, scheme, hi, part)
    check(e_hi < 0.75 * e_lo, f"{problem} {scheme}: error falls with n ({e_lo:.3g} -> {e_hi:.3g})")
# The reference run is a row with no error (not plotted), every other error is positive.
ot_ref = error("orszag-tang", "tp13", 24)
check(math.isnan(ot_ref), "Orszag-Tang reference row has no error")
check(error("orszag-tang", "const", 24) > 0, "Orszag-Tang const error positive")
# Kelvin-Helmholtz is scored against McNally et al.'s M(0.5) (the smoke runs
# stop at 0.5), which the app writes; so its best run is a plotted point too.
kh = [r for r in rows if r["problem"] == "kelvin-helmholtz"]
check(kh and all(abs(json.loads(r["error_parts"])["M_reference"] - 1.0501e-2) < 1e-12 for r in kh),
      "Kelvin-Helmholtz scored against McNally et al.'s M(0.5) = 1.0501e-2")
check(error("kelvin-helmholtz", "tp/tp", 24) > 0, "Kelvin-Helmholtz tp/tp 24 has an error")
# Sedov: both timestep schemes measured against the similarity solution, the
# individual steps within 10 % of the global steps' L1 (the issue's bound) in
# fewer particle updates.
for n in (12, 16):
    g, i = error("sedov", "global", n), error("sedov", "individual", n)
    check(0 < g and i <= 1.1 * g, f"sedov n={n}: L1 {i:.4g} individual against {g:.4g} global")
    upd = {r["scheme"]: json.loads(r["error_parts"])["particle_updates"] for r in rows
           if r["problem"] == "sedov" and int(r["resolution"]) == n}
    check(upd["individual"] < upd["global"], f"sedov n={n}: fewer updates ({upd})")
# Turbulence: both timestep schemes scored against the 1.5x global run's rms
# Mach, individual steps in fewer particle updates and within 10 % of the
# global steps' Mach at the same n (the driving sets the steady state; the
# scheme may move it by its scatter, a few per cent, not more).
for n in (8, 12):
    parts = {r["scheme"]: json.loads(r["error_parts"]) for r in rows
             if r["problem"] == "turbulence" and int(r["resolution"]) == n}
    check(set(parts) == {"global", "individual"}, f"turbulence n={n}: both schemes ({parts})")
    if set(parts) != {"global", "individual"}:
        continue
    g, i = parts["global"], parts["individual"]
    check(g["mach_rms_reference"] == i["mach_rms_reference"] and g["mach_rms_reference"] > 1,
          f"turbulence n={n}: one supersonic reference ({g['mach_rms_reference']})")
    check(abs(i["mach_rms"] / g["mach_rms"] - 1) < 0.1,
          f"turbulence n={n}: rms Mach {i['mach_rms']:.3f} individual, {g['mach_rms']:.3f} global")
    check(i["particle_updates"] < g["particle_updates"], f"turbulence n={n}: fewer updates")
check(os.path.isdir(os.path.join(outdir, "runs", "turbulence-global-n18")),
      "turbulence 1.5x reference ran")
# Brio-Wu's reference is a separate 8x run, not one of the plotted ones.
check(os.path.isdir(os.path.join(outdir, "runs", "brio-wu-tp13-n1024")), "Brio-Wu 8x reference ran")

md = open(os.path.join(outdir, "accuracy-cost.md")).read()
for p in ("sod", "brio-wu", "alfven", "orszag-tang", "kelvin-helmholtz", "sedov", "turbulence"):
    png = os.path.join(outdir, f"accuracy_cost_{p}.png")
    check(os.path.getsize(png) > 10000, f"{png} written")
    check(f"(accuracy_cost_{p}.png)" in md, f"report embeds {p}'s plot")
for text in ("cheapest", "most accurate", "Cost per step", "Effective resolution"):
    check(text in md, f"report says '{text}'")

# A rerun reuses every run.
second = run()
check(second.returncode == 0, "rerun exit 0")
ran = [line for line in second.stdout.splitlines() if line.startswith("[")]
check(ran and all(line.endswith("reused") for line in ran),
      f"rerun reuses all {len(ran)} runs")

bad = subprocess.run(["/usr/bin/python3", script, "--only", "sod,noh", "--bin", bindir, "--out",
                      outdir], capture_output=True, text=True)
check(bad.returncode != 0 and "noh" in bad.stderr, "--only with an unknown problem names it")

# ---- helpers on hand-made numbers ----
ac = load_module(script)


def row(scheme, n, err, wall, value=None):
    return {"problem": "orszag-tang", "scheme": scheme, "resolution": n, "measure": "E_mag(1) x",
            "error": err, "wall_seconds": wall,
            "error_parts": json.dumps({"E_mag": value if value is not None else 0.0})}


table = [row("const", 32, 0.4, 1.0, 1.0), row("const", 64, 0.2, 8.0, 2.0),
         row("const", 128, 0.1, 64.0, 3.0), row("tp13", 32, 0.15, 1.5, 2.5),
         row("tp13", 64, 0.05, 12.0, 3.5)]
lines = ac.by_scheme(table, "orszag-tang", "E_mag(1) x")
best = ac.cheapest_at(lines, 0.2)
check(best["const"]["resolution"] == 64 and best["tp13"]["resolution"] == 32,
      "cheapest run at or below 0.2: const 64, tp13 32")
check(ac.cheapest_at(lines, 0.01)["tp13"] is None, "no tp13 run reaches 0.01")
within = ac.most_accurate_within(lines, 10.0)
check(within["const"]["resolution"] == 64 and within["tp13"]["resolution"] == 32,
      "most accurate within 10 s: const 64, tp13 32")
# Along tp13's line, error 0.1 lies between its runs (0.15, 1.5 s) and (0.05, 12 s):
# log-log, wall = 1.5 (12 / 1.5)^(log(0.1/0.15) / log(0.05/0.15)).
w = ac.along_line(lines["tp13"], "error", "wall_seconds", 0.1)
w_hand = 1.5 * 8 ** (math.log(0.1 / 0.15) / math.log(0.05 / 0.15))
check(w is not None and abs(w - w_hand) < 1e-12, f"interpolated wall {w} vs {w_hand}")
check(ac.along_line(lines["tp13"], "error", "wall_seconds", 0.01) is None,
      "no interpolation outside a line's runs")
eff = {(r["scheme"], r["resolution"]): (n_eff, beyond)
       for _, r, _, n_eff, beyond, _ in ac.effective_resolution(
           table, "orszag-tang", lambda r: json.loads(r["error_parts"])["E_mag"], "const")}
n_eff, beyond = eff[("tp13", 32)]
# E = 2.5 lies halfway between const's 2 (n = 64) and 3 (n = 128) in log N: 64 sqrt(2).
check(abs(n_eff - 64 * math.sqrt(2)) < 1e-9 and not beyond, f"N_eff of tp13 32 = {n_eff}")
check(eff[("tp13", 64)] == (None, True), "tp13 64 beats every const run: reported as beyond")

checks.finish()
