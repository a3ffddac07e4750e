#!/usr/bin/python3
"""bench/dissipation on its smoke grid (n = 16 and 32, one wavelength, 2
periods): the CSV, figure and report exist; an explicit eta or nu of 1e-3 is
given back within 5 % (the decay rate measures the diffusivity); each
scheme's order p has the value its signal speed and switch imply; a rerun
reuses every run.

    test_dissipation.py SCRIPT BINDIR OUTDIR
"""

import csv
import math
import os
import shutil

from script_checks import ScriptChecks

checks = ScriptChecks("dissipation_script")
outdir, check = checks.outdir, checks.check

shutil.rmtree(outdir, ignore_errors=True)
first = checks.run_smoke()
print(first.stdout[-3000:], first.stderr[-2000:])
check(first.returncode == 0, f"smoke exit {first.returncode}")
for name in ("dissipation.csv", "dissipation_modes.md", "dissipation_modes.png"):
    check(os.path.exists(os.path.join(outdir, name)), f"{name} written")
with open(os.path.join(outdir, "dissipation.csv")) as f:
    rows = list(csv.DictReader(f))


def d_num(scheme, n):
    return [float(r["D_num"]) for r in rows if r["scheme"] == scheme and int(r["n"]) == n]


# The calibration: D - D_none gives back an explicit 1e-3 (Gamma = (nu + eta) k^2 / 2).
for scheme in ("explicit eta = 1e-3", "explicit nu = 1e-3"):
    for n in (16, 32):
        got = d_num(scheme, n)
        check(len(got) == 1 and abs(got[0] / 1e-3 - 1) < 0.05,
              f"{scheme} at n = {n} gives back 1e-3 within 5 % (got {got})")


def order(scheme):
    coarse, fine = d_num(scheme, 16), d_num(scheme, 32)
    if len(coarse) != 1 or len(fine) != 1 or coarse[0] <= 0 or fine[0] <= 0:
        return float("nan")
    h16, h32 = (float(r["h"]) for n in (16, 32) for r in rows if r["scheme"] == "none"
                and int(r["n"]) == n)
    return math.log(coarse[0] / fine[0]) / math.log(h16 / h32)


# Artificial viscosity with constant alpha: nu ~ alpha v_sig h with v_sig the
# sound speed, first order. Constant alpha_B with the cross signal speed
# |v_ab x rhat| ~ h |grad v|: eta ~ alpha_B h^2 |grad v|, second order; tp13's
# alpha_B = h |grad B| / |B| adds one more power of h.
p_visc, p_const, p_tp13 = order("const viscosity"), order("const (cross)"), order("tp13 (cross)")
print(f"orders: const viscosity {p_visc:.2f}, const alpha_B (cross) {p_const:.2f}, "
      f"tp13 (cross) {p_tp13:.2f}")
check(0.7 < p_visc < 1.3, f"constant viscosity is first order (p = {p_visc:.2f})")
check(1.5 < p_const < 2.5, f"constant alpha_B with the cross signal is second order "
      f"(p = {p_const:.2f})")
check(p_tp13 > p_const + 0.5, f"tp13 is higher order than constant alpha_B ({p_tp13:.2f} against "
      f"{p_const:.2f})")

stamps = {d: os.path.getmtime(os.path.join(outdir, "runs", d, "summary.json"))
          for d in os.listdir(os.path.join(outdir, "runs"))}
second = checks.run_smoke()
check(second.returncode == 0, f"rerun exit {second.returncode}")
check(all(os.path.getmtime(os.path.join(outdir, "runs", d, "summary.json")) == t
          for d, t in stamps.items()), "the rerun reused every run")
checks.finish()
