#!/usr/bin/python3
"""Plot a field-loop run: |B| at the first and last snapshot, and E_mag(t) / E_mag(0).

Usage:
    plot_field_loop.py --dir RUN --out FIG.png [--title T]

RUN holds the snapshots (snapshot_NNNN.hdf5, SWIFT layout with
MagneticFluxDensities) and energy.csv (columns time, magnetic) that
sph-field-loop writes. Particles are drawn as points coloured by |B| on a
common linear scale; a run with --no-snapshots gets the energy panel only.
Needs numpy, matplotlib and h5py.
"""

import argparse
import glob
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def snapshot(path):
    import h5py
    with h5py.File(path, "r") as f:
        x = f["PartType0/Coordinates"][:, :2]
        b = np.linalg.norm(f["PartType0/MagneticFluxDensities"][:, :2], axis=1)
        t = float(f["Header"].attrs["Time"])
    return x, b, t


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dir", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    csv = os.path.join(a.dir, "energy.csv")
    if not os.path.exists(csv):
        raise SystemExit(f"plot_field_loop.py: {csv}: no such file")
    with open(csv) as f:
        head = f.readline().strip().split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    t, emag = data[:, head.index("time")], data[:, head.index("magnetic")]
    snaps = sorted(glob.glob(os.path.join(a.dir, "snapshot_*.hdf5")))
    maps = [snaps[0], snaps[-1]] if len(snaps) >= 2 else []
    fig, axes = plt.subplots(1, len(maps) + 1, figsize=(5.2 * len(maps) + 4.5, 3.6), squeeze=False)
    axes = axes[0]
    vmax = None
    for ax, path in zip(axes, maps):
        x, b, ts = snapshot(path)
        vmax = vmax or max(b.max(), 1e-300)
        # Shift into the box centred on the origin (Coordinates are relative to the corner).
        sc = ax.scatter(x[:, 0] - 1.0, x[:, 1] - 0.5, c=b, s=2, cmap="magma", vmin=0, vmax=vmax)
        ax.set_aspect("equal")
        ax.set_xlim(-1, 1)
        ax.set_ylim(-0.5, 0.5)
        ax.set_title(f"|B| at t = {ts:.3g}")
        fig.colorbar(sc, ax=ax, shrink=0.8)
    ax = axes[-1]
    ax.plot(t, emag / emag[0], "-", color="C0")
    ax.set_xlabel("t (crossings)")
    ax.set_ylabel(r"$E_{mag}(t) / E_{mag}(0)$")
    ax.grid(alpha=0.3)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
