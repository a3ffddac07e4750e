#!/usr/bin/env python3
"""Orszag-Tang plots from a run folder: density and |B| maps at t = 0.5 and 1,
and magnetic energy against time (from energy.csv).

usage: plot_orszag_tang.py --dir OUT [--title T] [--compare OTHER_DIR ...]
"""
import argparse
import glob
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def snapshot_at(folder, t):
    best, best_dt = None, 1e30
    for path in sorted(glob.glob(f"{folder}/snapshot_*.hdf5")):
        with h5py.File(path, "r") as f:
            dt = abs(f["Header"].attrs["Time"][0] - t)
        if dt < best_dt:
            best, best_dt = path, dt
    return best if best_dt < 1e-6 else None


def grid_map(path, field):
    """Nearest-particle image on a regular grid (particles are near a lattice)."""
    with h5py.File(path, "r") as f:
        x = f["PartType0/Coordinates"][:, 0]
        y = f["PartType0/Coordinates"][:, 1]
        if field == "density":
            q = f["PartType0/Densities"][:]
        else:
            B = f["PartType0/MagneticFluxDensities"][:]
            q = np.sqrt((B ** 2).sum(axis=1))
        t = f["Header"].attrs["Time"][0]
        L = f["Header"].attrs["BoxSize"][:2]
    n = int(np.sqrt(len(x)))
    img = np.zeros((n, n))
    cnt = np.zeros((n, n))
    ix = np.clip((x / L[0] * n).astype(int), 0, n - 1)
    iy = np.clip((y / L[1] * n).astype(int), 0, n - 1)
    np.add.at(img, (iy, ix), q)
    np.add.at(cnt, (iy, ix), 1)
    img = np.where(cnt > 0, img / np.maximum(cnt, 1), np.nan)
    # fill empty pixels from neighbours so the map has no holes
    for _ in range(3):
        m = np.isnan(img)
        if not m.any():
            break
        pad = np.pad(img, 1, mode="wrap")
        stack = np.stack([pad[:-2, 1:-1], pad[2:, 1:-1], pad[1:-1, :-2], pad[1:-1, 2:]])
        img[m] = np.nanmean(stack, axis=0)[m]
    return img, t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", required=True)
    ap.add_argument("--title", default="Orszag-Tang vortex")
    ap.add_argument("--compare", nargs="*", default=[], help="other run folders for E_mag(t)")
    a = ap.parse_args()

    times = [t for t in (0.5, 1.0) if snapshot_at(a.dir, t)]
    if times:
        fig, axes = plt.subplots(2, len(times), figsize=(5 * len(times), 9), squeeze=False)
        for j, t in enumerate(times):
            path = snapshot_at(a.dir, t)
            for i, field in enumerate(("density", "|B|")):
                img, tt = grid_map(path, field)
                im = axes[i][j].imshow(img, origin="lower", extent=[-0.5, 0.5, -0.5, 0.5],
                                       cmap="inferno" if field == "density" else "viridis")
                axes[i][j].set_title(f"{field}, t = {tt:.2f}")
                fig.colorbar(im, ax=axes[i][j], shrink=0.8)
        fig.suptitle(a.title)
        fig.tight_layout()
        fig.savefig(f"{a.dir}/orszag-tang-maps.png", dpi=100)
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4))
    for folder in [a.dir] + a.compare:
        try:
            d = np.genfromtxt(f"{folder}/energy.csv", delimiter=",", names=True)
        except OSError as e:
            sys.exit(f"plot_orszag_tang: {e}")
        ax.plot(d["time"], d["magnetic"], label=folder.rstrip("/").split("/")[-1])
    ax.set_xlabel("t")
    ax.set_ylabel("magnetic energy")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(a.title)
    fig.tight_layout()
    fig.savefig(f"{a.dir}/orszag-tang-emag.png", dpi=110)


if __name__ == "__main__":
    main()
