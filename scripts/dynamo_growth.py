#!/usr/bin/python3
"""The small-scale dynamo from growth to saturation: E_mag/E_kin against t/T
for sph-turbulence runs on one log plot, and a markdown table of each run's
growth rate (with its uncertainty), saturation level (with its spread) and
time to saturation.

usage: dynamo_growth.py RUN_DIR [RUN_DIR ...] [--labels L ...] [--output PNG]
                        [--table MD] [--title TEXT]

The rules, set before the runs (the numbers the closing notes quote):
  saturation level  the median of E_mag/E_kin over the run's last 10 T, its
                    spread the 16th to 84th percentile there; the run counts as
                    saturated when ln(E_mag/E_kin) changes by less than ln 2
                    over those 10 T (least-squares slope times 10 T);
  time to saturation the first t/T from which the ratio stays within a factor
                    of 3 of that level (its running 1 T median does);
  growth phase      from 2 T (the driven flow is steady by then) to the first
                    sample above a tenth of the saturation level (of 1e-3 or a
                    tenth of the peak for a run that has not saturated);
  growth rate       the least-squares slope of ln(E_mag/E_kin) per T over the
                    growth phase; its uncertainty is the spread of the slopes
                    of the phase's four quarters (standard deviation / 2),
                    which, unlike the formal error of one fit, sees the
                    intermittency of a growth driven by a random flow.
"""

import argparse
import csv
import json
import os
import sys

import numpy as np

LAST = 10.0  # turnover times over which the saturated state is measured


def read_run(folder):
    """(t / T, E_mag / E_kin, summary) of an sph-turbulence run folder."""
    summary = json.load(open(os.path.join(folder, "summary.json")))
    params = summary["parameters"]
    turnover = summary.get("diagnostics", {}).get("turnover_time") or 1.0 / (
        2 * float(params["mach"]) * float(params["sound-speed"]))
    with open(os.path.join(folder, "energy.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows or "emag_over_ekin" not in rows[0]:
        raise SystemExit(f"dynamo_growth.py: {folder}/energy.csv has no emag_over_ekin column "
                         "(a hydro run?)")
    t = np.array([float(r["time"]) for r in rows]) / turnover
    ratio = np.array([float(r["emag_over_ekin"]) for r in rows])
    return t, ratio, summary


def running_median(t, y, width=1.0):
    """The median of y over the window [t - width, t] at each sample."""
    out = np.empty_like(y)
    lo = 0
    for i in range(len(t)):
        while t[lo] < t[i] - width:
            lo += 1
        out[i] = np.median(y[lo:i + 1])
    return out


def saturation(t, ratio):
    """{level, low, high, slope, saturated, t_sat} over the last LAST T."""
    if t[-1] - t[0] < LAST + 2:
        return None
    last = t >= t[-1] - LAST
    logs = np.log(ratio[last])
    slope = np.polyfit(t[last], logs, 1)[0]
    level = float(np.median(ratio[last]))
    low, high = np.percentile(ratio[last], [16, 84])
    smooth = running_median(t, ratio)
    within = np.abs(np.log(smooth / level)) < np.log(3.0)
    # the first time after which the running median never leaves the band
    outside = np.nonzero(~within)[0]
    start = outside[-1] + 1 if len(outside) else 0
    t_sat = float(t[start]) if start < len(t) else float("nan")
    return {"level": level, "low": float(low), "high": float(high), "slope": float(slope),
            "saturated": bool(abs(slope) * LAST < np.log(2.0)), "t_sat": t_sat}


def growth(t, ratio, sat, t_start=2.0):
    """(rate per T, its uncertainty, t0, t1) over the growth phase, or None."""
    ok = (t >= t_start) & (ratio > 0)
    if ok.sum() < 8:
        return None
    if sat and sat["saturated"]:
        level = 0.1 * sat["level"]
    else:
        level = min(1e-3, 0.1 * ratio[ok].max())
    above = np.nonzero(ok & (ratio > level))[0]
    end = above[0] if len(above) else len(t)
    use = np.nonzero(ok)[0]
    use = use[use < end]
    if len(use) < 8:
        return None
    tt, yy = t[use], np.log(ratio[use])
    rate = np.polyfit(tt, yy, 1)[0]
    edges = np.linspace(tt[0], tt[-1], 5)
    quarters = []
    for a, b in zip(edges[:-1], edges[1:]):
        part = (tt >= a) & (tt <= b)
        if part.sum() >= 3:
            quarters.append(np.polyfit(tt[part], yy[part], 1)[0])
    err = float(np.std(quarters, ddof=1) / np.sqrt(len(quarters))) if len(quarters) > 1 else \
        float("nan")
    return float(rate), err, float(tt[0]), float(tt[-1])


def describe(folder, label):
    t, ratio, summary = read_run(folder)
    sat = saturation(t, ratio)
    g = growth(t, ratio, sat)
    return {"label": label, "folder": folder, "t": t, "ratio": ratio, "sat": sat, "growth": g,
            "n": summary["parameters"]["n"], "wall": summary.get("wall_seconds"),
            "threads": summary.get("threads")}


def table(runs):
    lines = ["| run | n | t / T | growth rate per T | growth phase (t / T) | saturated "
             "| E_mag/E_kin at saturation (16-84 %) | time to saturation (t / T) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in runs:
        g, s = r["growth"], r["sat"]
        rate = f"{g[0]:.3g} +- {g[1]:.2g}" if g else "-"
        phase = f"{g[2]:.3g}-{g[3]:.3g}" if g else "-"
        if s:
            flat = "yes" if s["saturated"] else f"no (x{np.exp(s['slope'] * LAST):.3g} in {LAST:g} T)"
            level = f"{s['level']:.3g} ({s['low']:.3g}-{s['high']:.3g})"
            t_sat = f"{s['t_sat']:.3g}" if s["saturated"] else "-"
        else:
            flat, level, t_sat = "too short", "-", "-"
        lines.append(f"| {r['label']} | {r['n']}^3 | {r['t'][-1]:.3g} | {rate} | {phase} | {flat} "
                     f"| {level} | {t_sat} |")
    return "\n".join(lines) + "\n"


def plot(runs, output, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    for r in runs:
        (line,) = ax.semilogy(r["t"], r["ratio"], lw=1.0, label=r["label"])
        g = r["growth"]
        if g:
            phase = (r["t"] >= g[2]) & (r["t"] <= g[3])
            amp = np.exp(np.mean(np.log(r["ratio"][phase]) - g[0] * r["t"][phase]))
            fit_t = np.array([g[2], g[3]])
            ax.semilogy(fit_t, amp * np.exp(g[0] * fit_t), "--", color=line.get_color(), lw=0.8)
        s = r["sat"]
        if s and s["saturated"]:
            ax.axhspan(s["low"], s["high"], color=line.get_color(), alpha=0.12)
    ax.set_xlabel("t / T")
    ax.set_ylabel("E_mag / E_kin")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    tmp = output + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, output)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--labels", nargs="*", default=[])
    ap.add_argument("--output", default=None, help="the log plot (PNG)")
    ap.add_argument("--table", default=None, help="write the markdown table here too")
    ap.add_argument("--title", default="Mach 10 driven turbulence: E_mag / E_kin")
    a = ap.parse_args()
    labels = a.labels + [os.path.basename(os.path.normpath(d)) for d in a.runs[len(a.labels):]]
    for d in a.runs:
        for name in ("summary.json", "energy.csv"):
            if not os.path.exists(os.path.join(d, name)):
                raise SystemExit(f"dynamo_growth.py: {d}/{name} not found")
    runs = [describe(d, lab) for d, lab in zip(a.runs, labels)]
    text = table(runs)
    sys.stdout.write(text)
    if a.table:
        with open(a.table, "w") as f:
            f.write(text)
    if a.output:
        plot(runs, a.output, a.title)
        print(f"plot: {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
