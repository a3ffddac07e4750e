#!/usr/bin/python3
"""Maps of a 2D snapshot: density, pressure and abs(B) of every particle.

Usage:
    plot_map2d.py --snapshot S.hdf5 --out FIG.png [--title T]

S is a SWIFT-layout snapshot this engine writes (PartType0/Coordinates,
Densities, Pressures and, for MHD, MagneticFluxDensities). Particles are
drawn as points coloured by value (no kernel smoothing), so clumped or
paired particles show as they are. Needs numpy, matplotlib and h5py.
"""

import argparse
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--snapshot", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    import h5py
    with h5py.File(a.snapshot, "r") as f:
        g = f["PartType0"]
        x = g["Coordinates"][:, :2]
        box = f["Header"].attrs["BoxSize"][:2]
        panels = [("density", g["Densities"][:]), ("pressure", g["Pressures"][:])]
        if "MagneticFluxDensities" in g:
            panels.append(("|B|", np.linalg.norm(g["MagneticFluxDensities"][:], axis=1)))
        t = float(f["Header"].attrs["Time"])
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 4.0), squeeze=False)
    size = max(0.3, 6000.0 / len(x))
    for ax, (name, v) in zip(axes[0], panels):
        sc = ax.scatter(x[:, 0], x[:, 1], c=v, s=size, cmap="viridis", linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlim(0, box[0])
        ax.set_ylim(0, box[1])
        ax.set_title(f"{name}, t = {t:.3g}")
        fig.colorbar(sc, ax=ax, shrink=0.8)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
