#!/usr/bin/env python3
"""Stacked bars of microseconds per particle per step, per stage, for each
run of a bench_step CSV (case, size, threads, schedule).

usage: plot_bench.py --csv bench/results_step.csv --out bench/results_step.png
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STAGES = ["neighbours", "drift", "external", "external reduce", "density", "interactions",
          "gradients", "switches", "forces", "reduce", "integrate", "diagnostics"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    labels = [f"{r.get('case', 'hydro')}\n{r['n']}^3\n{r['threads']} thr\n{r['schedule']}"
              for r in rows]
    fig, ax = plt.subplots(figsize=(max(6, 1.1 * len(rows)), 4.5))
    bottom = [0.0] * len(rows)
    for st in STAGES:
        if st not in rows[0]:
            continue
        vals = [float(r[st]) for r in rows]
        ax.bar(range(len(rows)), vals, bottom=bottom, label=st)
        bottom = [b + v for b, v in zip(bottom, vals)]
    totals = [float(r["us_per_particle_step"]) for r in rows]
    ax.plot(range(len(rows)), totals, "k_", ms=30, mew=2, label="wall total")
    for i, t in enumerate(totals):
        ax.text(i, t * 1.02, f"{t:.2f}", ha="center", fontsize=8)
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylabel("microseconds per particle per step")
    ax.set_title("Whole step, 3D periodic box (wall share per stage; see bench_step --help)",
                 fontsize=10)
    ax.set_ylim(0, 1.35 * max(totals))  # room for the legend above the bars
    ax.legend(fontsize=7, ncol=5, loc="upper center")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
