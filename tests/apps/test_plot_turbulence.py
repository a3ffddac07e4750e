#!/usr/bin/python3
"""Checks scripts/plot_turbulence.py on synthetic SWIFT-layout snapshots:
the SPH column projection conserves mass exactly (small and edge-crossing
kernels included), renders a uniform lattice flat and a sinusoidal B_x with
the kernel's known smoothing factor, agrees with yt's SPH projection (where yt
is installed), and the script run end to end on a small run folder writes its
PNGs and density_pdf.json and recovers the width of a log-normal density PDF.

    /usr/bin/python3 tests/apps/test_plot_turbulence.py

Exits 0 on success, 1 on failure, 77 (ctest's skip code) without numpy,
h5py or matplotlib. PLOT_TURBULENCE_KEEP=FOLDER keeps the synthetic run
folders and their PNGs there for a look.
"""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import time

try:
    import h5py
    import matplotlib  # noqa: F401  (the script under test needs it)
    import numpy as np
except ImportError as e:
    print(f"test_plot_turbulence: SKIP: cannot import numpy, h5py or matplotlib ({e})",
          file=sys.stderr)
    sys.exit(77)

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "plot_turbulence.py")
MASS_TOLERANCE = 1e-10  # relative; the deposit is exact up to round-off
FLAT_RMS = 0.02         # rms deviation of a lattice's column density from rho L
RIPPLE = 0.01           # lattice ripple allowed on top of the kernel smoothing (B_x test)
SIGMA_TOLERANCE = 0.05  # relative error of the recovered sigma_s
YT_TOLERANCE = 0.01     # max relative difference from yt's projection

failures = []


def check(ok, message):
    print(f"test_plot_turbulence: {'ok  ' if ok else 'FAIL'} {message}")
    if not ok:
        failures.append(message)


def load_script():
    spec = importlib.util.spec_from_file_location("plot_turbulence", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_snapshot(path, time_, pos, mass, rho, H, box=1.0, B=None, vel=None):
    """A snapshot in the layout the engine writes (io/snapshot.cpp), with the
    groups and attributes yt 4.1's SWIFT frontend reads."""
    n = len(mass)
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        h.attrs["Code"] = np.bytes_("SWIFT")
        h.attrs["BoxSize"] = np.full(3, box)
        h.attrs["Dimension"] = np.array([3], dtype=np.int32)
        h.attrs["Time"] = np.array([time_])
        h.attrs["NumPart_ThisFile"] = np.array([n, 0, 0, 0, 0, 0, 0])
        h.attrs["NumPart_Total"] = np.array([n, 0, 0, 0, 0, 0, 0])
        h.attrs["NumPart_Total_HighWord"] = np.zeros(7, dtype=np.int64)
        h.attrs["MassTable"] = np.zeros(7)
        h.attrs["NumFilesPerSnapshot"] = np.array([1], dtype=np.int32)
        h.attrs["Redshift"] = np.array([0.0])
        h.attrs["Scale-factor"] = np.array([1.0])
        f.create_group("Code").attrs["Code"] = np.bytes_("spmhd")
        units = f.create_group("Units")
        for name in ("Unit mass in cgs (U_M)", "Unit length in cgs (U_L)",
                     "Unit time in cgs (U_t)", "Unit current in cgs (U_I)",
                     "Unit temperature in cgs (U_T)"):
            units.attrs[name] = np.array([1.0])
        f.create_group("Policy").attrs["cosmological integration"] = np.array([0], np.int32)
        f.create_group("Cosmology").attrs["Cosmological run"] = np.array([0], np.int32)
        f.create_group("Parameters")
        f.create_group("HydroScheme").attrs["Kernel function"] = np.bytes_("wendland_c2")
        f.create_group("SubgridScheme")
        f.create_group("RuntimePars").attrs["PeriodicBoundariesOn"] = np.array([1], np.int32)
        g = f.create_group("PartType0")
        g["Coordinates"] = pos
        g["Masses"] = mass
        g["Densities"] = rho
        g["Density"] = g["Densities"]  # yt 4.1's name, a hard link as the engine writes it
        g["SmoothingLength"] = H
        g["InternalEnergies"] = np.ones(n)
        g["ParticleIDs"] = np.arange(n, dtype=np.int64)
        g["Velocities"] = vel if vel is not None else np.zeros((n, 3))
        if B is not None:
            g["MagneticFluxDensities"] = B


def lattice(side, box=1.0, lower=-0.5):
    """side^3 cell-centred lattice positions in [lower, lower + box)."""
    x = lower + (np.arange(side) + 0.5) * box / side
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])


def test_mass_conservation(pt, work):
    rng = np.random.default_rng(7)
    pixels, n = 128, 4000
    pos = rng.random((n, 3)) - 0.5
    # support radii from a tenth of a pixel to 30 pixels
    H = np.exp(rng.uniform(np.log(0.1), np.log(30.0), n)) / pixels
    # a quarter of the particles within their own H of a box face
    edge = rng.random(n) < 0.25
    pos[edge, 0] = np.where(rng.random(edge.sum()) < 0.5, -0.5, 0.5 - 1e-12) \
        + rng.uniform(-1, 1, edge.sum()) * H[edge]
    pos[edge, 1] = np.where(rng.random(edge.sum()) < 0.5, -0.5, 0.5 - 1e-12) \
        + rng.uniform(-1, 1, edge.sum()) * H[edge]
    pos = np.mod(pos + 0.5, 1.0) - 0.5
    mass = rng.uniform(0.5, 2.0, n) / n
    rho = rng.uniform(0.1, 10.0, n)
    path = os.path.join(work, "mass.hdf5")
    write_snapshot(path, 0.0, pos, mass, rho, H)
    # how many particles' kernels hold no pixel centre (the nearest-pixel rule)
    centre = (np.floor((pos[:, :2] + 0.5) * pixels) + 0.5) / pixels - 0.5
    missed = np.sum(H < np.sqrt(((pos[:, :2] - centre) ** 2).sum(axis=1)))
    worst = 0.0
    for axis in (0, 1, 2):
        image = pt.project(path, "density", axis=axis, pixels=pixels)
        error = abs(image.sum() / pixels**2 / mass.sum() - 1)
        worst = max(worst, error)
    check(worst < MASS_TOLERANCE and missed > 0,
          f"column density integrates to the total mass: max relative error {worst:.2e} "
          f"over 3 axes (limit {MASS_TOLERANCE:g}); {missed} particles cover no pixel centre, "
          f"{edge.sum()} cross an edge")
    return worst


def test_uniform_lattice(pt):
    side, pixels = 32, 256
    pos = lattice(side)
    n = len(pos)
    snap = {"Coordinates": pos, "Masses": np.full(n, 1.0 / n), "Densities": np.ones(n),
            "SmoothingLength": np.full(n, 2.4 / side), "BoxSize": np.ones(3)}
    image = pt.project(snap, "density", pixels=pixels)
    rms = float(np.sqrt(np.mean((image - 1.0) ** 2)))
    check(rms < FLAT_RMS, f"32^3 lattice column density is flat: mean {image.mean():.6f}, "
          f"rms deviation from 1 = {rms:.2e} (limit {FLAT_RMS})")
    return rms


def kernel_fourier(pt, kH):
    """3D Fourier transform of the cubic M4 kernel of support H at k:
    int W(r) sin(kr)/(kr) 4 pi r^2 dr with r in units of H."""
    q = np.linspace(1e-9, 1, 20001)
    return np.trapz(pt.cubic_m4(q) * np.sinc(kH * q / np.pi) * 4 * np.pi * q**2, q)


def test_sinusoidal_bx(pt):
    """B_x = sin(2 pi y) through a unit box: the column is L sin(2 pi y),
    smoothed by the kernel. Convolving a sinusoid with an isotropic kernel
    multiplies it by the kernel's Fourier transform at k = 2 pi / L, here
    W^(kH = 2 pi 0.075) ~ 0.99, so the map should be W^ L sin(2 pi y) up to
    the lattice's ripple (< RIPPLE, cf. the flat-lattice check); against the
    unsmoothed column the bound is (1 - W^) + RIPPLE, about 2 %."""
    side, pixels = 32, 256
    H = 2.4 / side
    pos = lattice(side)
    n = len(pos)
    B = np.zeros((n, 3))
    B[:, 0] = np.sin(2 * np.pi * pos[:, 1])
    snap = {"Coordinates": pos, "Masses": np.full(n, 1.0 / n), "Densities": np.ones(n),
            "SmoothingLength": np.full(n, H), "BoxSize": np.ones(3),
            "MagneticFluxDensities": B}
    image = pt.project(snap, "Bx", pixels=pixels)
    y = -0.5 + (np.arange(pixels) + 0.5) / pixels
    analytic = np.sin(2 * np.pi * y)[:, None] * np.ones((1, pixels))  # rows are y
    factor = kernel_fourier(pt, 2 * np.pi * H)
    amplitude = float((image * analytic).sum() / (analytic**2).sum())
    error = float(np.abs(image - analytic).max())
    bound = (1 - factor) + RIPPLE
    check(error < bound and abs(amplitude / factor - 1) < RIPPLE,
          f"column B_x of sin(2 pi y): max |map - L sin| = {error:.4f} (bound "
          f"{bound:.4f} = kernel smoothing {1 - factor:.4f} + ripple {RIPPLE}); "
          f"fitted amplitude {amplitude:.5f}, expected {factor:.5f}")
    return error, amplitude, factor


def test_against_yt(pt, work):
    """yt 4.1's SPH projection of a lattice with a density wave agrees with
    project() (both use the cubic spline of support SmoothingLength)."""
    try:
        import yt
    except ImportError:
        print("test_plot_turbulence: skip comparison with yt (not installed)")
        return None
    yt.set_log_level(40)
    side, pixels = 16, 64
    pos = lattice(side)
    n = len(pos)
    rho = 1 + 0.5 * np.sin(2 * np.pi * pos[:, 0]) * np.cos(2 * np.pi * pos[:, 1])
    mass = rho / n  # equal volumes
    path = os.path.join(work, "yt_lattice.hdf5")
    write_snapshot(path, 0.0, pos, mass, rho, np.full(n, 2.4 / side))
    ds = yt.load(path)
    plot = yt.ProjectionPlot(ds, "z", ("gas", "density"), buff_size=(pixels, pixels))
    theirs = np.asarray(plot.frb[("gas", "density")].to("code_mass/code_length**2").d)
    ours = pt.project(path, "density", pixels=pixels)
    difference = float(np.abs(ours - theirs).max() / np.abs(theirs).max())
    check(difference < YT_TOLERANCE,
          f"agrees with yt's SPH projection: max relative difference {difference:.2e} "
          f"(limit {YT_TOLERANCE})")
    return difference


def write_run_folder(folder, sigma, magnetic=True, per_snapshot=8000):
    """Two snapshots at t = 2T and 3T (T = 0.5) whose volume-weighted
    s = ln(rho/rho0) is Gaussian with width sigma, and an energy.csv. Every
    particle has the same volume m/rho = 1/n, so s is drawn straight from the
    volume-weighted PDF and sigma_s has a relative sampling error of about
    1/sqrt(2 x 2n) = 0.6 %. (Equal masses would weight each particle by
    1/rho = exp(-s): the error would be ~2.5 % and the 5 % check a matter of
    the seed.)"""
    os.makedirs(folder, exist_ok=True)
    rng = np.random.default_rng(11)
    for k, t in enumerate((1.0, 1.5)):
        n = per_snapshot
        rho = np.exp(rng.normal(-0.5 * sigma**2, sigma, n))  # volume mean of rho is 1
        mass = rho / n
        H = 2.4 * (mass / rho) ** (1 / 3)
        pos = rng.random((n, 3)) - 0.5
        B = None
        if magnetic:
            B = np.zeros((n, 3))
            B[:, 0] = np.sin(2 * np.pi * pos[:, 1]) + 0.3 * rng.normal(size=n)
        write_snapshot(os.path.join(folder, f"snapshot_{k:04d}.hdf5"), t, pos, mass, rho, H,
                       B=B, vel=rng.normal(size=(n, 3)))
    time_ = np.linspace(0, 1.5, 31)
    kinetic = 50 * (1 - np.exp(-time_ / 0.1))
    columns = {"time": time_, "step": np.arange(31), "kinetic": kinetic,
               "mach_rms": 10 * (1 - np.exp(-time_ / 0.1)), "density_max": 1 + 100 * time_}
    if magnetic:
        columns.update({"magnetic": 1e-6 * np.exp(4 * time_ / 0.5) * np.maximum(kinetic, 1e-3),
                        "divb_error_mean": 1e-3 + 0 * time_, "divb_error_max": 1e-1 + 0 * time_,
                        "alpha_b_mean": 0.2 + 0 * time_, "alpha_b_max": 1.0 + 0 * time_})
    with open(os.path.join(folder, "energy.csv"), "w") as f:
        f.write(",".join(columns) + "\n")
        for row in zip(*columns.values()):
            f.write(",".join(f"{v:.10g}" for v in row) + "\n")


def run_script(*args):
    result = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
    if result.returncode != 0:
        print(result.stdout, result.stderr, file=sys.stderr)
    return result


def test_end_to_end(work):
    sigma = 1.5  # about sqrt(ln(1 + b^2 M^2)) at M = 10, b = 0.3
    mhd, hydro = os.path.join(work, "run_mhd"), os.path.join(work, "run_hydro")
    write_run_folder(mhd, sigma)
    write_run_folder(hydro, sigma, magnetic=False, per_snapshot=2000)
    result = run_script("--dir", mhd, "--title", "synthetic MHD", "--turnover", "0.5",
                        "--fit", "4", "0.5", "2.5", str(np.log(1e-6)), "--pixels", "128")
    check(result.returncode == 0, f"end-to-end MHD run exits 0 (got {result.returncode})")
    for name in ("turbulence_maps.png", "magnetic_growth.png", "density_pdf.png",
                 "density_pdf.json"):
        path = os.path.join(mhd, name)
        check(os.path.exists(path) and os.path.getsize(path) > 0, f"MHD run wrote {name}")
    leftovers = [f for f in os.listdir(mhd) if f.endswith(".tmp")]
    check(not leftovers, f"no temporary files left behind ({leftovers})")
    with open(os.path.join(mhd, "density_pdf.json")) as f:
        stats = json.load(f)
    error = abs(stats["sigma_s"] / sigma - 1)
    check(error < SIGMA_TOLERANCE and len(stats["snapshots"]) == 2,
          f"sigma_s of a log-normal sample: {stats['sigma_s']:.4f}, drawn {sigma} "
          f"(relative error {error:.3f}, limit {SIGMA_TOLERANCE}); mean_s "
          f"{stats['mean_s']:.3f} (expected about {-0.5 * sigma**2:.3f}), "
          f"{len(stats['snapshots'])} snapshots stacked")
    b_expected = np.sqrt(np.expm1(stats["sigma_s"] ** 2)) / stats["mach_rms"]
    check(stats["mach_rms"] is not None and abs(stats["b"] - b_expected) < 1e-12,
          f"b = {stats['b']:.4f} from sigma_s and mach_rms = {stats['mach_rms']:.3f}")
    check("sigma_s" in result.stdout, "sigma_s printed to stdout")

    result = run_script("--dir", hydro, "--turnover", "0.5", "--pixels", "64")
    check(result.returncode == 0 and os.path.exists(os.path.join(hydro, "turbulence_maps.png"))
          and not os.path.exists(os.path.join(hydro, "magnetic_growth.png")),
          "hydro run: maps and PDF written, no magnetic_growth.png")

    output = os.path.join(work, "compare", "bx_maps.png")
    result = run_script("--compare", mhd, mhd, mhd, "--labels", "const", "pm05", "tp13",
                        "--time", "1.0", "--output", output, "--pixels", "64")
    check(result.returncode == 0 and os.path.exists(output), "--compare writes its PNG")
    return stats["sigma_s"], error


def main():
    pt = load_script()
    keep = os.environ.get("PLOT_TURBULENCE_KEEP")  # a folder: keep the outputs there
    with tempfile.TemporaryDirectory() as tmp:
        work = keep or tmp
        os.makedirs(work, exist_ok=True)
        test_mass_conservation(pt, work)
        test_uniform_lattice(pt)
        test_sinusoidal_bx(pt)
        test_against_yt(pt, work)
        test_end_to_end(work)

        n = 64**3  # the app's resolution
        rng = np.random.default_rng(3)
        rho = np.exp(rng.normal(0.5, 1.0, n))
        snap = {"Coordinates": rng.random((n, 3)) - 0.5, "Masses": np.full(n, 1.0 / n),
                "Densities": rho, "SmoothingLength": 2.4 * (rho * n) ** (-1 / 3),
                "BoxSize": np.ones(3)}
        start = time.perf_counter()
        pt.project(snap, "density", pixels=256)
        print(f"test_plot_turbulence: info: projecting {n} particles on 256^2 took "
              f"{time.perf_counter() - start:.2f} s")
    if failures:
        print(f"test_plot_turbulence: {len(failures)} check(s) failed", file=sys.stderr)
        sys.exit(1)
    print("test_plot_turbulence: OK")


if __name__ == "__main__":
    main()
