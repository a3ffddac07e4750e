"""The field-strength axis: the 2D MHD blast and the Orszag-Tang vortex over
plasma beta, the Borve correction and cleaning each on and off, per
resistivity switch."""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from stability_map.common import (  # noqa: E402
    BOUNDS, CLUMPED_BELOW, RESISTIVITY, energy_error_series, growth, paint_cells, read_series,
    rows_above, run_axis, run_cached, save_figure, verdict_grid, write_csv,
)
from stability_map.pairing import PAIRED_SHARE  # noqa: E402


FIELD_READING = """What the field maps say. Without the Borve correction both problems clump
once the field dominates, for every resistivity switch and with cleaning or
without: the blast from beta 2e-4 (40-46 % of the particles paired for 125-230
rows, pairs down to 3e-5-5e-4 of a spacing), with beta 0.02 on the edge (2-4 %
paired in the run's last 7-9 rows: the clumping had begun when the run ended);
the Orszag-Tang vortex from beta 0.01 (16-19 % paired for 360-560 rows, pairs
to 0.005-0.03). Neither the switch nor the cleaning moves the edge: it is set
by the sign of the magnetic stress, which neither changes. Phillips & Monaghan
(1985) find the instability where the magnetic pressure exceeds the gas
pressure (beta < 1); both onsets here lie below that bound (the blast's between
0.02 and 2e-4, the vortex's between 10/3 and 0.01, where the local beta in the
vortex's low-pressure regions is smaller still), and no published onset beta
for these two problems was found. With the correction no cell collapses down
to beta 2e-6 and 1e-6: the blast holds every cell; the vortex is amber from
beta 0.01 on its energy error (1.2-2.1 % with cleaning, 2.7-4.6 % without and
still growing 3-15x over the run's second half) with 1-3 % of the particles
within half a spacing but none within 0.1. The correction removes the collapse,
not the error: its force term is not conservative (Price 2012), and a field
hundreds of times the gas pressure makes that term large. The uncorrected
vortex at the standard beta is amber too (1-2 % within half a spacing for
24-102 rows, none collapsed)."""


FIELD_COMBOS = [(True, True), (True, False), (False, True), (False, False)]  # (tensile, cleaning)


def combo_name(tensile, cleaning):
    return (("Borve" if tensile else "no correction") + ", "
            + ("cleaning" if cleaning else "no cleaning"))


# The Orszag-Tang vortex runs to the time the standard one takes to t = 0.5,
# in fast crossing times: a stronger field sets a faster clock.
OT_N, OT_STANDARD_BETA = 64, 10.0 / 3.0


def ot_t_end(beta):
    fast = lambda b: math.sqrt(1.0 + 1.2 / b)  # c_s = 1, v_A^2 = 1.2 / beta (orszag_tang.hpp)
    return 0.5 * fast(OT_STANDARD_BETA) / fast(beta)


FIELD_PROBLEMS = {"blast": "2D MHD blast (64^2, t = 0.02)",
                  "ot": f"Orszag-Tang ({OT_N}^2, to t = 0.5 in fast crossing times)"}


def field_cases(level):
    switches = {"smoke": ["tp13"], "quick": ["tp13"]}.get(level, RESISTIVITY)
    betas = {"smoke": [1, 2e-4], "quick": [1, 0.02, 2e-4]}.get(level, [1e2, 1, 0.02, 2e-4, 2e-6])
    ot_betas = {"smoke": [1e2, 1e-2], "quick": [1e2, OT_STANDARD_BETA, 1e-2]}.get(
        level, [1e2, OT_STANDARD_BETA, 1e-2, 1e-4, 1e-6])
    combos = FIELD_COMBOS[:3:2] if level == "smoke" else FIELD_COMBOS
    out = []
    for prob, bs in (("blast", betas), ("ot", ot_betas)):
        for r in switches:
            for t, c in combos:
                for b in bs:
                    flags = (f"--plasma-beta {b:g} --resistivity-switch {r}"
                             + ("" if t else " --no-tensile-correction")
                             + ("" if c else " --no-cleaning"))
                    if prob == "ot":
                        flags += f" --n {OT_N} --t-end {ot_t_end(b):.6g} --pair-series"
                    out.append({"problem": prob, "switch": r, "tensile": t, "cleaning": c,
                                "beta": b, "flags": flags})
    return out


def run_field(bindir, outdir, case):
    folder = os.path.join(outdir, "runs", ("field-" if case["problem"] == "blast" else "ot-")
                          + case["switch"] + ("" if case["tensile"] else "-notensile")
                          + ("" if case["cleaning"] else "-noclean") + f"-b{case['beta']:g}")
    app = "sph-mhd-blast" if case["problem"] == "blast" else "sph-orszag-tang"
    summary = run_cached(os.path.join(bindir, app), folder, case["flags"])
    return case, summary, read_series(folder, ["paired_fraction", "divb_error_mean", "total"])


# ... at this many synchronised times, each at least a step apart: a shock
# crosses a kernel diameter 2h in about 2h / (0.3 h / v_sig) ~ 7 steps, so a
# pair it brings together and parts again cannot stay paired for 20.
CLUMPED_ROWS = 20


def field_verdict(s, series):
    """(verdict, why, rows with more than PAIRED_SHARE paired).
    clumped: more than PAIRED_SHARE of the particles within half a spacing at
    CLUMPED_ROWS rows or more (a state that lasts) and the closest pair within
    CLUMPED_BELOW of a spacing (particles collapsing onto each other); degraded:
    one of the two alone (a close approach that passes, or pairs closer than
    half a spacing that last without collapsing), or the energy error or div B
    above its bound; stable otherwise."""
    st = s.get("stability", {})
    if s.get("status") != "ok" or not st.get("finite", False):
        return "failed", s.get("status", "?"), float("nan")
    paired = series["paired_fraction"]
    held = rows_above(paired, PAIRED_SHARE)
    peak = max((v for _, v in paired), default=0.0)
    sep = st.get("min_separation", {}).get("over_local_spacing", 1.0)
    lasting, collapsed = held >= CLUMPED_ROWS, not sep >= CLUMPED_BELOW
    if lasting and collapsed:
        return "clumped", f"{100 * peak:.0f} % paired for {held} rows, closest {sep:.2g}", held
    bad = []
    grew = {"energy_drift": growth(energy_error_series(series["total"])),
            "divb_error_weighted_max": growth(series["divb_error_mean"])}
    for key, name in (("energy_drift", "energy"), ("divb_error_weighted_max", "div B")):
        if not st.get(key, 0) < BOUNDS[key]:
            # Growing: still rising over the second half, not a jump that settled.
            trend = f", x{grew[key]:.2g} in the 2nd half" if grew[key] > 2 else ""
            bad.append(f"{name} {st.get(key, 0):.2g}{trend}")
    if collapsed:
        bad.append(f"close pair {sep:.2g}")
    if lasting:
        bad.append(f"{100 * peak:.0f} % within 0.5 for {held} rows")
    return (("degraded", "; ".join(bad)) if bad else ("stable", f"closest pair {sep:.2g}")) + (
        held,)


def draw_field(problem, rows, path):
    """One panel per resistivity switch: the correction and cleaning (rows)
    against beta (columns)."""
    switches = [sw for sw in RESISTIVITY if any(r["switch"] == sw for r in rows)]
    betas = sorted({r["beta"] for r in rows}, reverse=True)
    combos = [c for c in FIELD_COMBOS if any((r["tensile"], r["cleaning"]) == c for r in rows)]
    code = {"stable": 0, "degraded": 1, "clumped": 2, "failed": 2}
    fig, axes = plt.subplots(len(switches), 1, squeeze=False,
                             figsize=(1.55 * len(betas) + 2.6,
                                      len(switches) * (0.75 * len(combos) + 0.9) + 0.4))
    for ax, sw in zip(axes.flat, switches):
        grid = verdict_grid([r for r in rows if r["switch"] == sw], combos,
                            lambda r: (r["tensile"], r["cleaning"]), betas, lambda r: r["beta"])
        paint_cells(ax, grid, lambda c: code[c["verdict"]],
                    lambda c: c["verdict"] + "\n" + c["why"].replace("; ", "\n"), 5.5)
        ax.set_xticks(range(len(betas)), [f"{b:.3g}" for b in betas], fontsize=7)
        ax.set_yticks(range(len(combos)), [combo_name(*c) for c in combos], fontsize=7)
        ax.set_title(f"resistivity {sw}", fontsize=8)
    axes.flat[-1].set_xlabel("plasma beta" + (" outside the blast" if problem == "blast" else
                                               " (2 P0 / B0^2; 10/3 is the standard vortex)"),
                             fontsize=7)
    fig.suptitle(f"{FIELD_PROBLEMS[problem]}: green stable, amber degraded, red clumped or "
                 "failed", fontsize=8)
    save_figure(fig, path)


def field_report(rows):
    lines = ["## Field strength: the MHD blast and the Orszag-Tang vortex over plasma beta", "",
             f"Clumped: more than {100 * PAIRED_SHARE:g} % of the particles within half a local "
             f"spacing at {CLUMPED_ROWS} or more rows of energy.csv (a state that lasts: a "
             "shock crosses a kernel in about 7 steps) and the closest pair within "
             f"{CLUMPED_BELOW:g} of a spacing (a collapse, not a loose pair); degraded: one of the two alone, or the energy error above "
             f"{BOUNDS['energy_drift']:g} or the |B|^2-weighted h|div B|/|B| above "
             f"{BOUNDS['divb_error_weighted_max']:g} (with how much it grew over the run's "
             "second half where it more than doubled).", ""]
    for prob in FIELD_PROBLEMS:
        mine = [r for r in rows if r["problem"] == prob]
        if not mine:
            continue
        lines += [f"### {FIELD_PROBLEMS[prob]}", "",
                  f"![field {prob}](stability_map_field_{prob}.png)", ""]
        for sw in RESISTIVITY:
            for combo in FIELD_COMBOS:
                cells = sorted((r for r in mine if r["switch"] == sw
                                and (r["tensile"], r["cleaning"]) == combo),
                               key=lambda r: -r["beta"])
                if cells:
                    lines.append(f"- {sw}, {combo_name(*combo)}: {field_edge(cells)}.")
        lines.append("")
    return lines + [FIELD_READING, ""]


def field_edge(cells):
    """Where a row of cells (beta falling) first leaves stable, and where it clumps."""
    bad = [r for r in cells if r["verdict"] != "stable"]
    if not bad:
        return f"holds at every beta ({cells[0]['beta']:.3g} to {cells[-1]['beta']:.3g})"
    held = [r for r in cells if r["verdict"] == "stable" and r["beta"] > bad[0]["beta"]]
    clumps = [r for r in cells if r["verdict"] == "clumped"]
    text = (f"{bad[0]['verdict']} from beta {bad[0]['beta']:.3g} ({bad[0]['why']})"
            + (f", stable at beta {held[-1]['beta']:.3g} and above" if held else ""))
    if clumps and clumps[0] is not bad[0]:
        text += f"; clumped from {clumps[0]['beta']:.3g} ({clumps[0]['why']})"
    return text


def field_axis(a, level, report):
    def record(case, s, series):
        v, why, persistent = field_verdict(s, series)
        st = s.get("stability", {})
        paired = series["paired_fraction"]
        row = {"problem": case["problem"], "switch": case["switch"], "tensile": case["tensile"],
               "cleaning": case["cleaning"], "beta": case["beta"], "verdict": v, "why": why,
               "min_separation": st.get("min_separation", {}).get("over_local_spacing"),
               "paired_end": paired[-1][1] if paired else float("nan"),
               "paired_peak": max((v for _, v in paired), default=float("nan")),
               "paired_rows": persistent,
               "energy_drift": st.get("energy_drift"),
               "energy_growth": growth(energy_error_series(series["total"])),
               "divb_weighted": st.get("divb_error_weighted_max"),
               "divb_growth": growth(series["divb_error_mean"]),
               "steps": s.get("steps"), "wall_seconds": s.get("wall_seconds"),
               "flags": case["flags"]}
        return row, (f"{case['problem']} {case['switch']} "
                     f"{combo_name(case['tensile'], case['cleaning'])} beta "
                     f"{case['beta']:g}: {v} ({why})")

    rows = run_axis(a, "field", field_cases(level), run_field, record)
    write_csv(os.path.join(a.out, "field_map.csv"), rows)
    for prob in sorted({r["problem"] for r in rows}):
        draw_field(prob, [r for r in rows if r["problem"] == prob],
                   os.path.join(report, f"stability_map_field_{prob}.png"))
    return rows, field_report(rows)
