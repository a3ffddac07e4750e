#!/usr/bin/python3
"""Magnetic and kinetic energy spectra of sph-turbulence snapshots: the
particles are interpolated to a periodic grid with their own kernels (cubic
spline, support 2h, Shepard-normalised so that sparse voids are not read as
empty), transformed, and summed over shells of integer |k| L / 2 pi.

usage: turbulence_spectra.py SNAPSHOT [SNAPSHOT ...] [--labels L ...]
                             [--grid 64] [--output PNG] [--csv CSV] [--kazantsev]

E_M(k) = sum over the shell of |B_k|^2 / 2, E_K(k) = sum of |w_k|^2 / 2 with
w = sqrt(rho) v (the compressible convention of Federrath et al. 2011, so that
the sum over k is the kinetic energy). Each spectrum is divided by its total
so that a growing field's shape can be compared across times; --kazantsev
draws the k^(3/2) slope a small-scale dynamo's magnetic spectrum has in its
kinematic phase (Kazantsev 1968) through the first snapshot's spectrum.
"""

import argparse
import os
import sys

import numpy as np


def read(path):
    import h5py
    with h5py.File(path, "r") as f:
        p = f["PartType0"]
        box = np.asarray(f["Header"].attrs["BoxSize"], dtype=float)[:3]
        time = float(np.asarray(f["Header"].attrs["Time"]).ravel()[0])
        out = {"x": np.asarray(p["Coordinates"], dtype=float),
               "v": np.asarray(p["Velocities"], dtype=float),
               "m": np.asarray(p["Masses"], dtype=float),
               "rho": np.asarray(p["Densities"], dtype=float),
               "box": box, "time": time}
        # The support radius H: yt's SmoothingLength, or SWIFT's SmoothingLengths
        # times the kernel's H / h.
        if "SmoothingLength" in p:
            support = np.asarray(p["SmoothingLength"], dtype=float)
        else:
            gamma = float(np.asarray(f["HydroScheme"].attrs["Kernel gamma"]).ravel()[0])
            support = gamma * np.asarray(p["SmoothingLengths"], dtype=float)
        out["h"] = 0.5 * support  # the cubic spline below has its support at 2h
        out["B"] = (np.asarray(p["MagneticFluxDensities"], dtype=float)
                    if "MagneticFluxDensities" in p else None)
    return out


def cubic(q):
    """The 3D cubic spline M4 with support q < 2, normalised to unit volume (in h^3)."""
    w = np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
    return w / np.pi


def deposit(snap, grid):
    """Grid fields {rho, v (3), B (3)}: rho = sum m W, the rest Shepard-normalised
    interpolants sum V q W / sum V W with V = m / rho."""
    L = snap["box"][0]
    dx = L / grid
    x = np.mod(snap["x"], L)
    h, m, rho = snap["h"], snap["m"], snap["rho"]
    vol = m / rho
    fields = [snap["v"][:, k] for k in range(3)]
    if snap["B"] is not None:
        fields += [snap["B"][:, k] for k in range(3)]
    cells = grid**3
    sum_m = np.zeros(cells)
    sum_v = np.zeros(cells)
    sums = [np.zeros(cells) for _ in fields]
    base = np.floor(x / dx).astype(int)
    reach = np.ceil(2 * h / dx).astype(int)
    for r in np.unique(reach):
        sel = np.nonzero(reach == r)[0]
        xs, bs, hs = x[sel], base[sel], h[sel]
        for ox in range(-r, r + 1):
            for oy in range(-r, r + 1):
                for oz in range(-r, r + 1):
                    cell = bs + np.array([ox, oy, oz])
                    centre = (cell + 0.5) * dx
                    q = np.sqrt(((centre - xs) ** 2).sum(axis=1)) / hs
                    w = cubic(q) / hs**3
                    hit = w > 0
                    if not hit.any():
                        continue
                    idx = np.mod(cell[hit], grid)
                    flat = (idx[:, 0] * grid + idx[:, 1]) * grid + idx[:, 2]
                    wh = w[hit]
                    js = sel[hit]
                    sum_m += np.bincount(flat, weights=m[js] * wh, minlength=cells)
                    sum_v += np.bincount(flat, weights=vol[js] * wh, minlength=cells)
                    for s, f in zip(sums, fields):
                        s += np.bincount(flat, weights=vol[js] * f[js] * wh, minlength=cells)
    if (sum_v == 0).any():
        raise SystemExit(f"turbulence_spectra.py: {int((sum_v == 0).sum())} grid cells see no "
                         f"particle at --grid {grid}; use a coarser grid")
    shape = (grid, grid, grid)
    out = {"rho": sum_m.reshape(shape), "v": [(s / sum_v).reshape(shape) for s in sums[:3]]}
    out["B"] = [(s / sum_v).reshape(shape) for s in sums[3:]] if len(sums) > 3 else None
    return out


def shell_spectrum(components):
    """sum over the shells of integer |k| of |f_k|^2 / 2 (mean-square normalised:
    the sum over all k is the box mean of |f|^2 / 2)."""
    grid = components[0].shape[0]
    power = sum(np.abs(np.fft.fftn(c) / c.size) ** 2 for c in components)
    k1 = np.fft.fftfreq(grid, d=1.0 / grid)
    kk = np.sqrt(k1[:, None, None] ** 2 + k1[None, :, None] ** 2 + k1[None, None, :] ** 2)
    shells = np.rint(kk).astype(int).ravel()
    spec = 0.5 * np.bincount(shells, weights=power.ravel())
    k = np.arange(len(spec))
    keep = (k >= 1) & (k <= grid // 2)
    return k[keep], spec[keep]


def spectra(path, grid):
    snap = read(path)
    g = deposit(snap, grid)
    w = [np.sqrt(g["rho"]) * v for v in g["v"]]
    k, ek = shell_spectrum(w)
    em = shell_spectrum(g["B"])[1] if g["B"] is not None else None
    return snap["time"], k, ek, em


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("snapshots", nargs="+")
    ap.add_argument("--labels", nargs="*", default=[])
    ap.add_argument("--grid", type=int, default=64, help="grid cells per side (default 64)")
    ap.add_argument("--output", default=None, help="PNG with both spectra")
    ap.add_argument("--csv", default=None, help="write k, E_K, E_M per snapshot here")
    ap.add_argument("--kazantsev", action="store_true", help="draw the k^(3/2) slope")
    ap.add_argument("--title", default="Mach 10 turbulence: energy spectra (each over its total)")
    a = ap.parse_args()
    if a.grid < 8 or a.grid > 512:
        raise SystemExit(f"turbulence_spectra.py: --grid {a.grid} is outside [8, 512]")
    for p in a.snapshots:
        if not os.path.exists(p):
            raise SystemExit(f"turbulence_spectra.py: {p} not found")
    labels = a.labels + [os.path.basename(p) for p in a.snapshots[len(a.labels):]]
    results = []
    for p, lab in zip(a.snapshots, labels):
        t, k, ek, em = spectra(p, a.grid)
        results.append((lab, t, k, ek, em))
        peak = k[np.argmax(em)] if em is not None else float("nan")
        print(f"{lab}: t = {t:.4g}, E_kin = {ek.sum():.4g}, "
              + (f"E_mag = {em.sum():.4g}, magnetic spectrum peaks at k = {peak}"
                 if em is not None else "no field"))
    if a.csv:
        import csv
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)  # quotes a label with a comma in it
            w.writerow(["label", "time", "k", "E_kin", "E_mag"])
            for lab, t, k, ek, em in results:
                for i in range(len(k)):
                    w.writerow([lab, f"{t:.8g}", k[i], f"{ek[i]:.8g}",
                                f"{em[i] if em is not None else float('nan'):.8g}"])
    if a.output:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
        for lab, t, k, ek, em in results:
            axes[0].loglog(k, ek / ek.sum(), label=lab)
            if em is not None:
                axes[1].loglog(k, em / em.sum(), label=lab)
        if a.kazantsev and results and results[0][4] is not None:
            lab, t, k, ek, em = results[0]
            ref = 2
            y0 = em[ref] / em.sum()
            axes[1].loglog(k[:8], y0 * (k[:8] / k[ref]) ** 1.5, "k:", label="k^(3/2)")
        axes[0].set_title("kinetic, w = sqrt(rho) v", fontsize=9)
        axes[1].set_title("magnetic", fontsize=9)
        for ax in axes:
            ax.set_xlabel("k L / 2 pi")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
        axes[0].set_ylabel("E(k) / E")
        fig.suptitle(a.title, fontsize=9)
        fig.tight_layout()
        tmp = a.output + ".tmp.png"
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, a.output)
        print(f"plot: {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
