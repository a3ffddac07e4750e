#!/usr/bin/python3
"""Plot a radial profile of particles against the exact solution.

Usage:
    plot_radial.py --particles P.csv --exact E.csv --out FIG.png
                   [--column rho] [--xmax R] [--title T] [--exact-label L]

Both CSVs have a header with a column r and the plotted column (rho by
default); the particle file has one row per particle (drawn as points, thinned
to at most 40,000), the exact file a curve. A second panel draws P when the
particle file has it and the plotted column is not P. Used by sph-sedov,
sph-noh and sph-gresho. Needs only numpy and matplotlib.
"""

import argparse
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"rho": r"density $\rho$", "P": r"pressure $P$", "v_phi": r"$v_\phi$",
          "v_r": r"$v_r$"}


def read(path, columns):
    with open(path) as f:
        header = f.readline().strip().split(",")
    missing = [c for c in columns if c not in header]
    if missing:
        raise SystemExit(f"plot_radial.py: {path} has no column {', '.join(missing)} "
                         f"(it has {', '.join(header)})")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {c: data[:, header.index(c)] for c in header}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--particles", required=True)
    ap.add_argument("--exact", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--column", default="rho")
    ap.add_argument("--xmax", type=float, default=None)
    ap.add_argument("--title", default="")
    ap.add_argument("--exact-label", default="exact")
    a = ap.parse_args()
    part = read(a.particles, ["r", a.column])
    exact = read(a.exact, ["r", a.column])
    panels = [a.column] + (["P"] if "P" in part and a.column != "P" else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.2), squeeze=False)
    step = max(1, len(part["r"]) // 40000)
    for ax, col in zip(axes[0], panels):
        ax.plot(part["r"][::step], part[col][::step], ".", ms=1.5, color="C0", alpha=0.5,
                label="particles")
        if col in exact:
            ax.plot(exact["r"], exact[col], "-", color="k", lw=1.2, label=a.exact_label)
        ax.set_xlabel("r")
        ax.set_ylabel(LABELS.get(col, col))
        if a.xmax:
            ax.set_xlim(0, a.xmax)
        ax.grid(alpha=0.3)
    axes[0][0].legend(loc="best", fontsize=8, markerscale=6)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
