#!/usr/bin/env python3
"""Plot 1D tube profiles (particles) with optional reference plateau segments.

usage: plot_tube.py --csv P.csv --out FIG.png --columns rho,vx,P [--refs R.json] [--title T]

P.csv has a header with x and the named columns; R.json maps a column name to a
list of [x0, x1, value] segments drawn as red lines (reference states).
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABELS = {"rho": r"density $\rho$", "P": "pressure $P$", "vx": "$v_x$", "vy": "$v_y$",
          "vz": "$v_z$", "By": "$B_y$", "Bz": "$B_z$", "u": "internal energy $u$",
          "alpha_B": r"resistivity $\alpha_B$"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--columns", required=True)
    ap.add_argument("--refs")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    try:
        data = np.genfromtxt(a.csv, delimiter=",", names=True)
    except OSError as e:
        sys.exit(f"plot_tube: cannot read {a.csv}: {e}")
    cols = a.columns.split(",")
    missing = [c for c in ["x"] + cols if c not in data.dtype.names]
    if missing:
        sys.exit(f"plot_tube: {a.csv} lacks column(s) {missing}; it has {data.dtype.names}")
    refs = json.load(open(a.refs)) if a.refs else {}
    n = len(cols)
    ncol = 2 if n > 3 else 1
    nrow = (n + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(6 * ncol, 2.6 * nrow), sharex=True, squeeze=False)
    order = np.argsort(data["x"])
    for k, c in enumerate(cols):
        ax = axes[k // ncol][k % ncol]
        ax.plot(data["x"][order], data[c][order], ".", ms=2.5, label=f"SPH ({len(order)} particles)")
        for j, (x0, x1, v) in enumerate(refs.get(c, [])):
            ax.plot([x0, x1], [v, v], "r-", lw=2, label="reference plateau" if j == 0 else None)
        ax.set_ylabel(LABELS.get(c, c))
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=8)
    for k in range(n, nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("x")
    fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
