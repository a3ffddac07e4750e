"""The field's dynamic range: sph-field-decades over the number of decades,
per cleaning setting and resistivity switch."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from stability_map.common import (  # noqa: E402
    BOUNDS, RESISTIVITY, paint_cells, run_axis, run_cached, save_figure, verdict_grid, write_csv,
)


DECADE_READING = """What the decades map says: cleaning, not the resistivity switch, limits the
field's dynamic range. Without cleaning every switch keeps one relative error
across up to 14 decades (the medians of the decades agree within 1.00-1.23x;
the ideal induction equation is linear in B, so each decade should see the
same relative error). With cleaning the decades' errors spread past 2x from 6
to 8 decades and the weakest decade's error exceeds its field from 10 decades,
whatever the cleaning speed or the subcycles: the hyperbolic-parabolic cleaning
(Tricco & Price 2012) carries an absolute div B error, set by the strong-field
decades, into decades whose field is 1e-10 as large; a faster wave or more
subcycles carry it faster, not less of it. The scale-free measure is this
project's own test; no published number to compare with was found."""


# The cleaning settings on the decades axis: (name, flags).
DECADE_CLEANING = [("no cleaning", "--no-cleaning"), ("cleaning, c_h = v_fast", ""),
                   ("cleaning, c_h = 3 v_fast", "--clean-factor 3"),
                   ("cleaning + 4 subcycles", "--clean-subcycles 4")]


LOST_ABOVE = 1.0     # a decade's median relative error above 1: its field is noise


SCALE_SPREAD = 2.0   # the medians of the decades differ by more than 2x: not scale free


def decade_cases(level):
    switches = {"smoke": ["tp13"], "quick": ["tp13"]}.get(level, RESISTIVITY)
    decades = {"smoke": [4, 14], "quick": [4, 10, 14]}.get(level, [2, 4, 6, 8, 10, 12, 14])
    cleaning = (DECADE_CLEANING[:2] if level != "default" else DECADE_CLEANING)
    return [{"switch": r, "cleaning": name, "decades": d,
             "flags": f"--decades {d:g} --resistivity-switch {r} {flags}".strip()}
            for r in switches for name, flags in cleaning for d in decades]


def run_decades(bindir, outdir, case):
    tag = {name: k for k, (name, _) in enumerate(DECADE_CLEANING)}[case["cleaning"]]
    folder = os.path.join(outdir, "runs", f"decades-{case['switch']}-clean{tag}-d{case['decades']:g}")
    return case, run_cached(os.path.join(bindir, "sph-field-decades"), folder, case["flags"])


def decade_verdict(s):
    """(verdict, why, worst decade's median, spread). lost (red): some decade's
    median relative error above LOST_ABOVE; degraded: the medians spread by more
    than SCALE_SPREAD, or div B or the energy above their bounds; failed: the
    run stopped."""
    st, d = s.get("stability", {}), s.get("diagnostics", {})
    if s.get("status") != "ok" or not st.get("finite", False):
        return "failed", s.get("status", "?"), float("nan"), float("nan")
    medians = [row["median"] for row in d.get("decades", [])]
    worst, spread = max(medians, default=float("nan")), d.get("spread", float("nan"))
    if not worst <= LOST_ABOVE:
        k = medians.index(worst)
        return "lost", f"decade {d['decades'][k]['decade']}: error {worst:.2g}", worst, spread
    bad = [f"spread {spread:.3g}"] if not spread <= SCALE_SPREAD else []
    bad += [f"{name} {st.get(key, 0):.2g}" for key, name in
            (("energy_drift", "energy"), ("divb_error_weighted_max", "div B"))
            if not st.get(key, 0) < BOUNDS[key]]
    return (("degraded", "; ".join(bad)) if bad else
            ("stable", f"spread {spread:.3g}")) + (worst, spread)


def draw_decades(rows, path):
    switches = [sw for sw in RESISTIVITY if any(r["switch"] == sw for r in rows)]
    decades = sorted({r["decades"] for r in rows})
    cleaning = [n for n, _ in DECADE_CLEANING if any(r["cleaning"] == n for r in rows)]
    code = {"stable": 0, "degraded": 1, "lost": 2, "failed": 2}
    fig, axes = plt.subplots(len(switches), 1, squeeze=False,
                             figsize=(1.1 * len(decades) + 2.6,
                                      len(switches) * (0.55 * len(cleaning) + 0.9) + 0.4))
    for ax, sw in zip(axes.flat, switches):
        grid = verdict_grid([r for r in rows if r["switch"] == sw], cleaning,
                            lambda r: r["cleaning"], decades, lambda r: r["decades"])
        paint_cells(ax, grid, lambda c: code[c["verdict"]],
                    lambda c: f"{c['worst_median']:.2g}\nx{c['spread']:.3g}", 6)
        ax.set_xticks(range(len(decades)), [f"{d:g}" for d in decades], fontsize=7)
        ax.set_yticks(range(len(cleaning)), cleaning, fontsize=7)
        ax.set_title(f"resistivity {sw}", fontsize=8)
    axes.flat[-1].set_xlabel("decades |B| spans across the box", fontsize=7)
    fig.suptitle("Field decades (128 x 32, t = 1): worst decade's median relative error and "
                 "the spread of the medians;\ngreen scale free, amber spread > 2, red a decade "
                 "lost (error > 1)", fontsize=8)
    save_figure(fig, path)


def decade_report(rows):
    lines = ["## Dynamic range of the field: the field decades case", "",
             "![decades](stability_map_decades.png)", "",
             "A weak field falls by the given number of decades across the box and is wound "
             "up by a shear flow; the error is measured decade by decade against the exact "
             f"field. Lost: some decade's median relative error above {LOST_ABOVE:g} (the "
             "error exceeds the field, which is noise there); degraded: the decades' medians "
             f"differ by more than {SCALE_SPREAD:g}x (the scheme is not scale free: the ideal "
             "MHD equations are linear in B, so every decade should see the same relative "
             "error), or the energy or div B above their bounds.", ""]
    for sw in RESISTIVITY:
        for name, _ in DECADE_CLEANING:
            cells = sorted((r for r in rows if r["switch"] == sw and r["cleaning"] == name),
                           key=lambda r: r["decades"])
            if not cells:
                continue
            bad = [r for r in cells if r["verdict"] != "stable"]
            if not bad:
                text = f"scale free to {cells[-1]['decades']:g} decades"
            else:
                lost = [r for r in cells if r["verdict"] == "lost"]
                text = (f"{bad[0]['verdict']} from {bad[0]['decades']:g} decades "
                        f"({bad[0]['why']})" + (f", a decade lost from {lost[0]['decades']:g} "
                                                f"({lost[0]['why']})" if lost and lost[0]
                                                is not bad[0] else ""))
            lines.append(f"- {sw}, {name}: {text}.")
    return lines + ["", DECADE_READING, ""]


def decade_axis(a, level, report):
    def record(case, s):
        v, why, worst, spread = decade_verdict(s)
        st = s.get("stability", {})
        row = {"switch": case["switch"], "cleaning": case["cleaning"],
               "decades": case["decades"], "verdict": v, "why": why, "worst_median": worst,
               "spread": spread, "divb_weighted": st.get("divb_error_weighted_max"),
               "energy_drift": st.get("energy_drift"), "steps": s.get("steps"),
               "wall_seconds": s.get("wall_seconds"), "flags": case["flags"]}
        return row, f"{case['switch']} {case['cleaning']} {case['decades']:g} decades: {v} ({why})"

    rows = run_axis(a, "decades", decade_cases(level), run_decades, record)
    write_csv(os.path.join(a.out, "decades_map.csv"), rows)
    draw_decades(rows, os.path.join(report, "stability_map_decades.png"))
    return rows, decade_report(rows)
