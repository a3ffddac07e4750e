#!/usr/bin/python3
"""Checks the dynamo study's two scripts on inputs with known answers.

scripts/dynamo_growth.py on synthetic energy.csv files: a ratio that grows as
exp(0.7 t / T) from 1e-10 and saturates at 3e-2 (with 20 % noise) gives back
the rate within 2 %, the level within 10 %, a time to saturation within 1 T of
where the exponential reaches a third of the level (the script's rule: from
then on the ratio stays within a factor of 3 of it), and 'saturated'; one
still growing at the end is not saturated.

scripts/turbulence_spectra.py on a 24^3 lattice with B_x = A sin(2 pi 2 y) and
v_z = V sin(2 pi 3 x): the magnetic spectrum holds 95 % or more of its energy
in shell k = 2, the kinetic one in k = 3, and each total is the mode's energy
times the square of the cubic spline's Fourier transform at that k (the
interpolation's smoothing) within 3 %.

scripts/numerical_reynolds.py: on the same kind of lattice, the SPH estimate
of <|curl v|^2 + (4/3)(div v)^2> gives V^2 k^2 F^2 / 2 for a shear wave and
(4/3) V^2 k^2 F^2 / 2 for a compressive one within 0.5 %, F being the SPH
gradient's response at k summed here over the lattice's own offsets (0.968
at k h = 0.3, the continuum kernel's 0.985 less the lattice's error); on synthetic runs growing at 0.8, 0.5 and 0.2 per T with eta =
0.01, 0.03 and 0.1, a switch growing at 0.35 gets eta_num = sqrt(0.03 x 0.1)
(halfway in ln eta) and Rm_num = v_rms L / eta_num; one growing faster than
every explicit run is given as a bound.

    /usr/bin/python3 tests/apps/test_dynamo_scripts.py

Exits 0 on success, 1 on failure, 77 (ctest's skip code) without numpy or h5py.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError as e:
    print(f"test_dynamo_scripts: SKIP ({e})", file=sys.stderr)
    sys.exit(77)

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
GROWTH = os.path.join(ROOT, "scripts", "dynamo_growth.py")
SPECTRA = os.path.join(ROOT, "scripts", "turbulence_spectra.py")
REYNOLDS = os.path.join(ROOT, "scripts", "numerical_reynolds.py")
failures = []


def check(ok, message):
    print(f"test_dynamo_scripts: {'ok  ' if ok else 'FAIL'} {message}")
    if not ok:
        failures.append(message)


def synthetic_run(folder, t_end, rate=0.7, level=3e-2, seed=3):
    """energy.csv and summary.json of a run whose E_mag/E_kin grows at rate per T
    from 1e-10 at t = 0 and saturates at level (log-normal noise of 20 %)."""
    os.makedirs(folder, exist_ok=True)
    T = 0.05
    rng = np.random.default_rng(seed)
    t = np.arange(0, t_end + 1e-9, 0.02)
    ideal = np.minimum(1e-10 * np.exp(rate * t), level)
    ratio = ideal * np.exp(0.2 * rng.standard_normal(len(t)) * (ideal >= level))
    with open(os.path.join(folder, "energy.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "emag_over_ekin"])
        for ti, r in zip(t, ratio):
            w.writerow([ti * T, r])
    json.dump({"parameters": {"n": "32", "mach": "10", "sound-speed": "1"},
               "diagnostics": {"turnover_time": T}, "wall_seconds": 1.0, "threads": 1},
              open(os.path.join(folder, "summary.json"), "w"))
    return np.log(level / 3 / 1e-10) / rate  # where the exponential reaches level / 3


def test_growth(work):
    meets = synthetic_run(os.path.join(work, "saturated"), 60)
    synthetic_run(os.path.join(work, "growing"), 25)
    table = os.path.join(work, "table.md")
    png = os.path.join(work, "growth.png")
    run = subprocess.run([sys.executable, GROWTH, os.path.join(work, "saturated"),
                          os.path.join(work, "growing"), "--labels", "sat", "grow",
                          "--table", table, "--output", png], capture_output=True, text=True)
    check(run.returncode == 0, f"dynamo_growth.py exit {run.returncode}: {run.stderr[-300:]}")
    rows = [line.split("|")[1:-1] for line in open(table) if line.startswith("| sat")
            or line.startswith("| grow")]
    check(len(rows) == 2, f"two table rows ({len(rows)})")
    if len(rows) == 2:
        sat, grow = [[c.strip() for c in r] for r in rows]
        rate = float(sat[3].split("+-")[0])
        check(abs(rate - 0.7) < 0.014, f"growth rate {rate} within 2 % of 0.7")
        check(sat[5] == "yes", f"the saturated run counts as saturated ({sat[5]})")
        level = float(sat[6].split()[0])
        check(abs(level / 3e-2 - 1) < 0.1, f"saturation level {level} within 10 % of 0.03")
        t_sat = float(sat[7])
        check(abs(t_sat - meets) < 1.0, f"time to saturation {t_sat} within 1 T of {meets:.3g}")
        check(grow[5].startswith("no"), f"the growing run is not saturated ({grow[5]})")
        grate = float(grow[3].split("+-")[0])
        check(abs(grate - 0.7) < 0.014, f"the growing run's rate {grate} within 2 % of 0.7")
    check(os.path.exists(png) and os.path.getsize(png) > 5000, "the log plot is written")
    bad = subprocess.run([sys.executable, GROWTH, os.path.join(work, "nowhere")],
                         capture_output=True, text=True)
    check(bad.returncode != 0 and "not found" in bad.stderr, "a missing run folder is named")


def cubic_transform(k, h):
    """int W(r, h) exp(i k.r) d^3r for the cubic spline with support 2h."""
    r = np.linspace(1e-9, 2 * h, 20001)
    q = r / h
    w = np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, 0.25 * (2 - q) ** 3) / (np.pi * h**3)
    return np.trapz(4 * np.pi * r**2 * w * np.sinc(k * r / np.pi), r)


def test_spectra(work):
    n, A, V = 24, 0.3, 2.0
    x = -0.5 + (np.arange(n) + 0.5) / n
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    pos = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    N = len(pos)
    h = 1.2 / n
    B = np.zeros((N, 3))
    B[:, 0] = A * np.sin(2 * np.pi * 2 * (pos[:, 1] + 0.5))
    vel = np.zeros((N, 3))
    vel[:, 2] = V * np.sin(2 * np.pi * 3 * (pos[:, 0] + 0.5))
    path = os.path.join(work, "lattice.hdf5")
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header")
        hd.attrs["BoxSize"] = np.ones(3)
        hd.attrs["Time"] = np.array([0.25])
        g = f.create_group("PartType0")
        g["Coordinates"] = pos
        g["Velocities"] = vel
        g["Masses"] = np.full(N, 1.0 / N)
        g["Densities"] = np.ones(N)
        g["SmoothingLength"] = np.full(N, 2 * h)  # the support radius H
        g["MagneticFluxDensities"] = B
    out_csv = os.path.join(work, "spectra.csv")
    run = subprocess.run([sys.executable, SPECTRA, path, "--grid", "24", "--csv", out_csv,
                          "--output", os.path.join(work, "spectra.png"), "--kazantsev"],
                         capture_output=True, text=True)
    check(run.returncode == 0, f"turbulence_spectra.py exit {run.returncode}: {run.stderr[-300:]}")
    if run.returncode != 0:
        return
    rows = list(csv.DictReader(open(out_csv)))
    k = np.array([int(r["k"]) for r in rows])
    em = np.array([float(r["E_mag"]) for r in rows])
    ek = np.array([float(r["E_kin"]) for r in rows])
    check(em[k == 2].sum() >= 0.95 * em.sum(), f"E_M in k = 2: {em[k == 2].sum() / em.sum():.4f}")
    check(ek[k == 3].sum() >= 0.95 * ek.sum(), f"E_K in k = 3: {ek[k == 3].sum() / ek.sum():.4f}")
    want_m = 0.25 * A**2 * cubic_transform(2 * np.pi * 2, h) ** 2
    want_k = 0.25 * V**2 * cubic_transform(2 * np.pi * 3, h) ** 2
    check(abs(em.sum() / want_m - 1) < 0.03, f"E_M {em.sum():.5g} against {want_m:.5g}")
    check(abs(ek.sum() / want_k - 1) < 0.03, f"E_K {ek.sum():.5g} against {want_k:.5g}")
    bad = subprocess.run([sys.executable, SPECTRA, path, "--grid", "4"], capture_output=True,
                         text=True)
    check(bad.returncode != 0 and "--grid 4" in bad.stderr, "a grid outside [8, 512] is named")


def lattice_snapshot(path, velocity_of):
    """A 24^3 lattice in the unit box, rho = 1, h = 1.2 / 24, v = velocity_of(pos)."""
    n = 24
    x = (np.arange(n) + 0.5) / n
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    pos = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    N = len(pos)
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header")
        hd.attrs["BoxSize"] = np.ones(3)
        hd.attrs["Time"] = np.array([0.25])
        g = f.create_group("PartType0")
        g["Coordinates"] = pos
        g["Velocities"] = velocity_of(pos)
        g["Masses"] = np.full(N, 1.0 / N)
        g["Densities"] = np.ones(N)
        g["SmoothingLengths"] = np.full(N, 1.2 / n)


def explicit_run(folder, eta, rate, switch="const", alpha_b=0, subcycles=0, wobble=0.0):
    """energy.csv and summary.json of a turbulence run growing at rate per T
    (wobble: an added wobble sin(2 pi t / 7) in ln E, so its quarters' slopes differ)."""
    os.makedirs(folder, exist_ok=True)
    T = 0.05
    t = np.arange(0, 20 + 1e-9, 0.05)
    with open(os.path.join(folder, "energy.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "kinetic", "emag_over_ekin", "mach_rms", "driving_power"])
        for ti in t:
            growth = rate * ti + wobble * np.sin(2 * np.pi * ti / 7)
            w.writerow([ti * T, 45.0, 1e-10 * np.exp(growth), 9.5, 1200.0])
    json.dump({"parameters": {"mach": "10", "sound-speed": "1", "eta": str(eta),
                              "alpha-b": str(alpha_b), "resistivity-switch": switch,
                              "clean-subcycles": str(subcycles), "out": folder},
               "wall_seconds": 1.0}, open(os.path.join(folder, "summary.json"), "w"))


def test_reynolds(work):
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import numerical_reynolds

    V, k, n = 2.0, 2 * np.pi, 24
    h = 1.2 / n
    # The estimate's response to sin(k y): sum over the lattice's offsets d of
    # (1/N) sin(k d_y) (-W'(r) d_y / r) / k, W the cubic spline (support 2h).
    span = np.arange(-3, 4) / n
    dx, dy, dz = (a.ravel() for a in np.meshgrid(span, span, span, indexing="ij"))
    r = np.sqrt(dx**2 + dy**2 + dz**2)
    q = r / h
    dw = np.where(q < 1, -3 * q + 2.25 * q**2, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))
    dw = dw / (np.pi * h**4)
    inside = r > 0
    F = np.sum(np.sin(k * dy[inside]) * -dw[inside] * dy[inside] / r[inside]) / n**3 / k
    shear = os.path.join(work, "shear.hdf5")
    lattice_snapshot(shear, lambda p: np.column_stack(
        [V * np.sin(k * p[:, 1]), np.zeros(len(p)), np.zeros(len(p))]))
    got = numerical_reynolds.dissipation_norm(shear)
    want = V**2 * k**2 * F**2 / 2
    check(abs(got / want - 1) < 0.005, f"<|curl v|^2> of a shear wave {got:.4g} against {want:.4g}")
    compressive = os.path.join(work, "compressive.hdf5")
    lattice_snapshot(compressive, lambda p: np.column_stack(
        [V * np.sin(k * p[:, 0]), np.zeros(len(p)), np.zeros(len(p))]))
    got = numerical_reynolds.dissipation_norm(compressive)
    want = 4.0 / 3.0 * V**2 * k**2 * F**2 / 2
    check(abs(got / want - 1) < 0.005, f"(4/3)<(div v)^2> of a compressive wave {got:.4g} against "
          f"{want:.4g}")

    runs = []
    for eta, rate in ((0.01, 0.8), (0.03, 0.5), (0.1, 0.2)):
        runs.append(os.path.join(work, f"eta{eta}"))
        explicit_run(runs[-1], eta, rate)
    explicit_run(os.path.join(work, "switch"), 0, 0.35, "tp13", 1, wobble=0.3)
    explicit_run(os.path.join(work, "fast"), 0, 0.9, "tp13", 1)
    # A second family (as if without subcycles) that would put eta_num elsewhere.
    others = []
    for eta, rate in ((0.03, 0.2), (0.1, 0.1)):
        others.append(os.path.join(work, f"other{eta}"))
        explicit_run(others[-1], eta, rate, subcycles=4)
    table = os.path.join(work, "reynolds.md")
    run = subprocess.run([sys.executable, REYNOLDS, "--explicit", *runs, "--compare", *others,
                          "--switch", f"mid={work}/switch", f"fast={work}/fast", "--table", table,
                          "--output", os.path.join(work, "reynolds.png")],
                         capture_output=True, text=True)
    check(run.returncode == 0, f"numerical_reynolds.py exit {run.returncode}: {run.stderr[-300:]}")
    if run.returncode != 0:
        return
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[1:-1]]
            for line in open(table) if line.startswith("| mid") or line.startswith("| fast")}
    rate, err = numerical_reynolds.growth_rate(numerical_reynolds.read(f"{work}/switch"),
                                               (2.0, 16.0))
    curve = [(0.01, 0.8), (0.03, 0.5), (0.1, 0.2)]
    want_eta = numerical_reynolds.eta_at_rate(curve, rate)[0]
    eta = float(rows["mid"][2].split()[0])
    check(abs(eta / want_eta - 1) < 0.01 and abs(want_eta / np.sqrt(0.003) - 1) < 0.1,
          f"eta_num {eta} near sqrt(0.03 x 0.1) (the wobble moves the rate to {rate:.3f})")
    rm = float(rows["mid"][3].split()[0])
    check(abs(rm / (9.5 * 0.5 / eta) - 1) < 0.01, f"Rm_num {rm} is v_rms L / eta_num")
    low = numerical_reynolds.eta_at_rate(curve, rate + err)[0]
    high = numerical_reynolds.eta_at_rate(curve, rate - err)[0]
    check(err > 0.01 and f"({low:.3g} to {high:.3g})" in rows["mid"][2] and low < eta < high,
          f"eta_num's range is that of rate +- err = {rate:.3f} +- {err:.3f}: {rows['mid'][2]}")
    check(rows["fast"][2].startswith("<") and rows["fast"][3].startswith(">"),
          f"a switch faster than every explicit run gets bounds ({rows['fast'][2:4]})")
    compared = [line for line in open(table) if "(--compare)" in line]
    check(len(compared) == 2 and "4 cleaning subcycles" in compared[0],
          f"the --compare family is tabulated with its subcycles ({compared})")
    mixed = subprocess.run([sys.executable, REYNOLDS, "--explicit", *runs, others[0], "--switch",
                            f"mid={work}/switch"], capture_output=True, text=True)
    check(mixed.returncode != 0 and "differ in --clean-subcycles" in mixed.stderr,
          f"runs with and without subcycles are refused as one family: {mixed.stderr[-200:]}")
    bad = subprocess.run([sys.executable, REYNOLDS, "--explicit", f"{work}/switch", "--switch",
                          f"x={work}/switch"], capture_output=True, text=True)
    check(bad.returncode != 0 and "not an alpha_B = 0 run" in bad.stderr,
          "a switch run given as an explicit one is refused")


def main():
    with tempfile.TemporaryDirectory() as work:
        test_growth(work)
        test_spectra(work)
        test_reynolds(work)
    if failures:
        print(f"test_dynamo_scripts: {len(failures)} check(s) failed", file=sys.stderr)
        return 1
    print("test_dynamo_scripts: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
