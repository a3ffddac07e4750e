"""The pairing axis: sph-pairing (a perturbed 16^3 lattice at rest, Dehnen &
Aly 2012) per kernel over hfact."""

import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from stability_map.common import (  # noqa: E402
    paint_cells, run_axis, run_cached, save_figure, verdict_grid, write_csv,
)


PAIRED_SHARE = 0.01     # more than 1 % of the particles closer than half a spacing


PERSISTENT_SHARE = 0.9  # ... at 90 % of the steps from 3/4 of the run on


SUPPORT = {"cubic": 2.0, "quartic": 2.5, "quintic": 3.0, "wendland-c2": 2.0,
           "wendland-c4": 2.0, "wendland-c6": 2.0}


def pairing_cases(level):
    kernels = {"smoke": ["cubic", "wendland-c4"],
               "quick": ["cubic", "quintic", "wendland-c2", "wendland-c4"]}.get(
        level, list(SUPPORT))
    hfacts = {"smoke": [1.5], "quick": [1.0, 1.2, 1.5, 1.8, 2.2]}.get(
        level, [1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.8, 2.0, 2.2])
    return [{"kernel": k, "hfact": h, "neighbours": 4.0 / 3.0 * 3.141592653589793 *
             (SUPPORT[k] * h) ** 3, "flags": f"--kernel {k} --hfact {h:g}"}
            for k in kernels for h in hfacts]


def run_pairing(bindir, outdir, case):
    folder = os.path.join(outdir, "runs", f"pairing-{case['kernel']}-hfact{case['hfact']:g}")
    summary = run_cached(os.path.join(bindir, "sph-pairing"), folder,
                         case["flags"] + " --dt-out 0.1")
    if "error" in summary:
        return case, summary, []
    with open(os.path.join(folder, "energy.csv")) as f:
        series = [(float(r["time"]), float(r["paired_fraction"])) for r in csv.DictReader(f)]
    return case, summary, series


def pairing_verdict(summary, series):
    """(verdict, paired share at the end, share of late steps paired, peak share)."""
    if summary.get("status") != "ok" or not series:
        return "failed", float("nan"), float("nan"), float("nan")
    t_end = series[-1][0]
    late = [f for t, f in series if t >= 0.75 * t_end - 1e-12]
    persistent = sum(f > PAIRED_SHARE for f in late) / len(late)
    peak = max(f for _, f in series)
    if persistent >= PERSISTENT_SHARE:
        v = "paired"
    elif peak > PAIRED_SHARE:
        v = "transient"
    else:
        v = "stable"
    return v, series[-1][1], persistent, peak


def draw_pairing(rows, path):
    kernels = [k for k in SUPPORT if any(r["kernel"] == k for r in rows)]
    hfacts = sorted({r["hfact"] for r in rows})
    code = {"stable": 0, "transient": 1, "paired": 2, "failed": 2}
    grid = verdict_grid(rows, kernels, lambda r: r["kernel"], hfacts, lambda r: r["hfact"])
    fig, ax = plt.subplots(figsize=(1.05 * len(hfacts) + 2.4, 0.75 * len(kernels) + 1.7))
    paint_cells(ax, grid, lambda c: code[c["verdict"]],
                lambda c: f"{100 * c['paired_end']:.1f}%\nN {c['neighbours']:.0f}", 6.5)
    ax.set_xticks(range(len(hfacts)), [f"{h:g}" for h in hfacts])
    ax.set_xlabel("hfact (N: neighbours within the support)")
    ax.set_yticks(range(len(kernels)), kernels)
    ax.set_title("pairing on a perturbed 16^3 lattice, t = 2: share paired at the end; green "
                 "stable, amber transient, red paired", fontsize=8)
    save_figure(fig, path)


def pairing_report(rows):
    lines = ["## Pairing: kernel against neighbour number", "",
             "![pairing](stability_map_pairing.png)", "",
             f"Paired: more than {100 * PAIRED_SHARE:g} % of the particles closer than half a "
             f"local spacing at {100 * PERSISTENT_SHARE:g} % of the steps from t = 1.5 on; "
             "transient: above that share at some step only; the cell gives the share at "
             "t = 2 and the neighbour number.", ""]
    for k in SUPPORT:
        mine = sorted((r for r in rows if r["kernel"] == k), key=lambda r: r["hfact"])
        if not mine:
            continue
        paired = [r for r in mine if r["verdict"] == "paired"]
        if paired:
            first = paired[0]
            held = [r for r in mine if r["hfact"] < first["hfact"] and r["verdict"] == "stable"]
            below = (f"; stable at hfact {held[-1]['hfact']:g} (N {held[-1]['neighbours']:.0f})"
                     if held else "; no stable cell below it")
            again = [r for r in mine if r["hfact"] > paired[-1]["hfact"]]
            after = (f"; not paired again from hfact {again[0]['hfact']:g} "
                     f"(N {again[0]['neighbours']:.0f}: {again[0]['verdict']})" if again else "")
            inside = [r for r in mine if first["hfact"] < r["hfact"] < paired[-1]["hfact"]
                      and r["verdict"] != "paired"]
            gaps = ("; " + ", ".join(f"{r['verdict']} at hfact {r['hfact']:g} (N "
                                     f"{r['neighbours']:.0f})" for r in inside)
                    + " inside that range: the edge is not one threshold" if inside else "")
            lines.append(f"- {k}: pairs from hfact {first['hfact']:g} (N "
                         f"{first['neighbours']:.0f}, {100 * first['paired_end']:.1f} % paired at "
                         f"t = 2){below}{after}{gaps}; paired cells: "
                         + ", ".join(f"{r['hfact']:g}" for r in paired) + ".")
        else:
            lines.append(f"- {k}: never pairs persistently (hfact {mine[0]['hfact']:g} to "
                         f"{mine[-1]['hfact']:g}, N {mine[0]['neighbours']:.0f} to "
                         f"{mine[-1]['neighbours']:.0f}); transient at "
                         + (", ".join(f"{r['hfact']:g}" for r in mine
                                      if r["verdict"] == "transient") or "none") + ".")
    cubic = sorted((r for r in rows if r["kernel"] == "cubic" and r["verdict"] == "paired"),
                   key=lambda r: r["hfact"])
    onset = (f"the cubic's first paired cell here is N {cubic[0]['neighbours']:.0f}"
             if cubic else "the cubic never paired here")
    wendland = [r for r in rows if r["kernel"].startswith("wendland")]
    held = all(r["verdict"] == "stable" for r in wendland)
    lines += ["", "Against the literature: Dehnen & Aly (2012) find the cubic spline unstable "
              f"to pairing beyond about 60 neighbours in 3D; {onset}. They find the Wendland "
              "kernels stable at every neighbour number; here "
              + ("every Wendland cell holds" if held else "some Wendland cell does not hold")
              + (f" (N {min(r['neighbours'] for r in wendland):.0f} to "
                 f"{max(r['neighbours'] for r in wendland):.0f})" if wendland else "")
              + ". No published neighbour number was found for where the cubic stops pairing "
              "again at large N, for its stable cells inside the paired range, nor for the "
              "quartic and quintic splines on this test (higher-order B-splines are generally "
              "reported to pair only at larger N than the cubic, which the map agrees with "
              "over its range; a run of t = 2 on one seeded 16^3 lattice may be too short for "
              "a slow growth, and another seed may move single cells).", ""]
    return lines


def pairing_axis(a, level, report):
    def record(case, s, series):
        v, end, persistent, peak = pairing_verdict(s, series)
        row = {"kernel": case["kernel"], "hfact": case["hfact"],
               "neighbours": case["neighbours"], "verdict": v, "paired_end": end,
               "paired_late_share": persistent, "paired_peak": peak,
               "closest_pair": s.get("diagnostics", {}).get("closest_pair_over_spacing"),
               "wall_seconds": s.get("wall_seconds"), "flags": case["flags"]}
        return row, (f"{case['kernel']} hfact {case['hfact']:g}: {v} ({100 * end:.2f} % paired "
                     f"at the end, {100 * persistent:.0f} % of the late steps)")

    rows = run_axis(a, "pairing", pairing_cases(level), run_pairing, record)
    write_csv(os.path.join(a.out, "pairing_map.csv"), rows)
    draw_pairing(rows, os.path.join(report, "stability_map_pairing.png"))
    return rows, pairing_report(rows)
