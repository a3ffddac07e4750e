#!/usr/bin/python3
"""Orszag-Tang magnetic energy against time for every resolution, one panel
per resistivity switch (the seed's figure), and the effective resolution
table: the N at which constant alpha_B = 1 would reach each run's E_mag.

usage: orszag_tang_resolution.py RUN_DIR [RUN_DIR ...] [--times 0.5 1]
                                 [--output PNG] [--table MD]

Each RUN_DIR is an sph-orszag-tang run (energy.csv and summary.json; its n
and --resistivity-switch are read from the summary), or a prefix P with
P-energy.csv and P-summary.json (the copies kept in docs/results/orszag_tang). E_mag at a time is
interpolated linearly between the two energy.csv rows around it. N_eff:
linear interpolation of the const runs' E_mag against ln N, not
extrapolated ("> N" where a run keeps more than the highest const run, "< N"
where less than the lowest).
"""

import argparse
import csv
import json
import os
import sys

import numpy as np

BASELINE = "const"


def read(folder):
    if os.path.isdir(folder):
        summary_path, energy_path = (os.path.join(folder, "summary.json"),
                                     os.path.join(folder, "energy.csv"))
    else:
        summary_path, energy_path = folder + "-summary.json", folder + "-energy.csv"
    try:
        summary = json.load(open(summary_path))
        with open(energy_path) as f:
            rows = list(csv.DictReader(f))
    except FileNotFoundError as e:
        sys.exit(f"orszag_tang_resolution.py: {folder}: {e.strerror}: {e.filename}")
    if summary.get("app") != "sph-orszag-tang":
        sys.exit(f"orszag_tang_resolution.py: {folder} is not an sph-orszag-tang run "
                 f"(app {summary.get('app')})")
    p = summary["parameters"]
    return {"folder": folder, "n": int(p["n"]), "switch": p["resistivity-switch"],
            "t": np.array([float(r["time"]) for r in rows]),
            "emag": np.array([float(r["magnetic"]) for r in rows]),
            "t_end": float(p["t-end"]), "wall": summary.get("wall_seconds"),
            "threads": summary.get("threads")}


def emag_at(run, t):
    if t > run["t"][-1] + 1e-12:
        return None
    return float(np.interp(t, run["t"], run["emag"]))


def n_eff(base, value):
    """(N_eff, bound): bound '' inside the const runs' range, '>' or '<' outside."""
    ns = np.array([n for n, _ in base], dtype=float)
    vals = np.array([v for _, v in base])
    if len(base) < 2 or not np.all(np.diff(vals) > 0):
        return None, "?"
    if value > vals[-1]:
        return ns[-1], ">"
    if value < vals[0]:
        return ns[0], "<"
    return float(np.exp(np.interp(value, vals, np.log(ns)))), ""


def table(runs, times):
    lines = ["| t | switch | n | E_mag | N_eff | N_eff / n | wall (threads) |",
             "|---|---|---|---|---|---|---|"]
    switches = [s for s in ("const", "pm05", "tp13") if any(r["switch"] == s for r in runs)]
    switches += sorted({r["switch"] for r in runs} - set(switches))
    for t in times:
        base = sorted((r["n"], emag_at(r, t)) for r in runs
                      if r["switch"] == BASELINE and emag_at(r, t) is not None)
        for s in switches:
            for r in sorted((r for r in runs if r["switch"] == s), key=lambda r: r["n"]):
                v = emag_at(r, t)
                if v is None:
                    continue
                ne, bound = n_eff(base, v)
                if ne is None:
                    eff = ratio = "-"
                elif bound:
                    eff, ratio = f"{bound} {ne:.0f}", f"{bound} {ne / r['n']:.2g}"
                else:
                    eff, ratio = f"{ne:.0f}", f"{ne / r['n']:.2f}"
                wall = f"{r['wall']:.0f} s ({r['threads']})" if r["wall"] else "-"
                lines.append(f"| {t:g} | {s} | {r['n']}^2 | {v:.5f} | {eff} | {ratio} | {wall} |")
    return "\n".join(lines) + "\n"


def plot(runs, output):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    switches = [s for s in ("const", "pm05", "tp13") if any(r["switch"] == s for r in runs)]
    ns = sorted({r["n"] for r in runs})
    colours = {n: plt.cm.viridis(i / max(1, len(ns) - 1)) for i, n in enumerate(ns)}
    fig, axes = plt.subplots(1, len(switches), figsize=(5 * len(switches), 4.2), sharey=True,
                             squeeze=False)
    for ax, s in zip(axes[0], switches):
        for r in sorted((r for r in runs if r["switch"] == s), key=lambda r: r["n"]):
            ax.plot(r["t"], r["emag"], color=colours[r["n"]], label=f"{r['n']}^2")
        if s != BASELINE:
            top = max((r for r in runs if r["switch"] == BASELINE), key=lambda r: r["n"],
                      default=None)
            if top:
                ax.plot(top["t"], top["emag"], "k:", lw=1, label=f"const {top['n']}^2")
        ax.set_title(f"{s}" + (" (alpha_B = 1)" if s == "const" else ""))
        ax.set_xlabel("t")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("magnetic energy")
    fig.suptitle("Orszag-Tang vortex: E_mag(t) per resistivity switch and resolution")
    fig.tight_layout()
    fig.savefig(output, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")  # or a prefix
    ap.add_argument("--times", nargs="+", type=float, default=[0.5, 1.0])
    ap.add_argument("--output", help="the E_mag(t) panels (PNG)")
    ap.add_argument("--table", help="write the markdown table here too")
    args = ap.parse_args()
    runs = [read(f) for f in args.runs]
    text = table(runs, args.times)
    print(text)
    if args.table:
        with open(args.table, "w") as f:
            f.write(text)
    if args.output:
        plot(runs, args.output)


if __name__ == "__main__":
    main()
