"""The shock axis: sph-shock-tube over Mach number and plasma beta, per
viscosity switch (1D) and per resistivity switch with cleaning on and off
(the perturbed 2D slab)."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from stability_map.common import (  # noqa: E402
    BOUNDS, RESISTIVITY, VISCOSITY, paint_cells, run_axis, run_cached, save_figure, write_csv,
)


# What the closest-pair verdicts mean, from measurements of the final states
# (nearest and second-nearest neighbour of every particle, 2026-12-17).
READING = """What the shock map says: every cell holds. From Mach 5 on, the planar
shock through the perturbed 2D slab brings a few isolated pairs to 0.16-0.35
of the local spacing (2 to 4 particles of 1,600, each with its next neighbour
about three times further away), at every beta and for every resistivity
switch, with cleaning or without; the collapse floor of 0.1 (it separates these
from the tensile and pairing instabilities' pairs, 1e-5 to 0.05 of a spacing)
calls them what the first picture below shows, close approaches at the front.
The first version of this map held its floor at 1/3 and coloured 115 of 125
MHD cells amber for that reason alone. A planar shock is not where these
schemes break; the axes below reach the edges."""


def cases(level):
    machs = {"smoke": [2, 10], "quick": [2, 10, 100]}.get(level, [2, 5, 10, 30, 100])
    betas = {"smoke": [1, 1e-3], "quick": [1, 1e-3, 1e-6]}.get(level, [1, 1e-2, 1e-3, 1e-4, 1e-6])
    smoke = level == "smoke"
    out = []
    for v in VISCOSITY[:1] if smoke else VISCOSITY:
        for m in machs:
            out.append({"scheme": f"hydro-visc-{v}", "mach": m, "beta": None,
                        "flags": f"--dim 1 --n 200 --mach {m} --viscosity-switch {v}"})
    for r in RESISTIVITY[-1:] if smoke else RESISTIVITY:
        for clean in (True,) if smoke else (True, False):
            scheme = f"mhd-{r}-{'clean' if clean else 'noclean'}"
            for b in betas:
                for m in machs:
                    flags = (f"--dim 2 --n 100 --perturbation 0.05 --mach {m} --mhd "
                             f"--plasma-beta {b:g} --resistivity-switch {r}"
                             + ("" if clean else " --no-cleaning"))
                    out.append({"scheme": scheme, "mach": m, "beta": b, "flags": flags})
    return out


def run(bindir, outdir, case):
    name = case["scheme"] + f"-M{case['mach']:g}" + (
        "" if case["beta"] is None else f"-b{case['beta']:g}")
    return case, run_cached(os.path.join(bindir, "sph-shock-tube"),
                            os.path.join(outdir, "runs", name), case["flags"])


def verdict(s):
    st = s.get("stability", {})
    if s.get("status") != "ok" or not st.get("finite", False):
        return "failed", [s.get("status", "?") + ": " + s.get("error", "")[:80]]
    d = s.get("diagnostics", {})
    values = {"energy_drift": st.get("energy_drift", 0),
              "divb_error_weighted_max": st.get("divb_error_weighted_max", 0),
              "plateau_error": d.get("plateau_error", 0), "overshoot": d.get("overshoot", 0),
              "l1_density": d.get("l1_density", 0)}
    bad = [f"{k} {v:.3g}" for k, v in values.items() if not v < BOUNDS[k]]
    sep = st.get("min_separation", {}).get("over_local_spacing", 1.0)
    if not sep > BOUNDS["min_separation"]:
        bad.append(f"min_separation {sep:.3g}")
    return ("degraded" if bad else "stable"), bad


def draw_shock(rows, path):
    """One panel for the 1D hydro tubes (a row per viscosity switch) and one per
    MHD scheme (a row per plasma beta), Mach number across."""
    machs = sorted({r["mach"] for r in rows})
    code = {"stable": 0, "degraded": 1, "failed": 2}
    hydro = sorted({r["scheme"] for r in rows if r["beta"] is None})
    panels = ([("hydro, 1D tube: viscosity switch", [(s.replace("hydro-visc-", ""), s, None)
                                                     for s in hydro])] if hydro else [])
    for sch in sorted({r["scheme"] for r in rows if r["beta"] is not None}):
        betas = sorted({r["beta"] for r in rows if r["scheme"] == sch}, reverse=True)
        panels.append((f"{sch}: plasma beta", [(f"{b:g}", sch, b) for b in betas]))
    cols = min(4, len(panels))
    nrows = (len(panels) + cols - 1) // cols
    height = max(len(p[1]) for p in panels)

    def text_of(c):
        text = "failed" if c["verdict"] == "failed" else f"L1 {c['l1']:.3f}"
        if c["verdict"] == "degraded":
            text += "\n" + c["why"].split(";")[0].replace("min_separation", "min sep")
        return text

    fig, axes = plt.subplots(nrows, cols, squeeze=False,
                             figsize=(cols * (0.75 * len(machs) + 1.3),
                                      nrows * (0.42 * height + 1.1) + 0.5))
    for k, ax in enumerate(axes.flat):
        if k >= len(panels):
            ax.axis("off")
            continue
        title, lines = panels[k]
        grid = [[None] * len(machs) for _ in lines]
        for r in rows:
            for i, (_, sch, beta) in enumerate(lines):
                if r["scheme"] == sch and r["beta"] == beta:
                    grid[i][machs.index(r["mach"])] = r
        paint_cells(ax, grid, lambda c: code[c["verdict"]], text_of, 5.5)
        ax.set_xticks(range(len(machs)), [f"{m:g}" for m in machs], fontsize=7)
        ax.set_yticks(range(len(lines)), [label for label, _, _ in lines], fontsize=7)
        ax.set_title(title, fontsize=8)
    fig.suptitle("Shock tubes, Mach number across (fast magnetosonic for MHD): green stable, "
                 "amber degraded, red failed; L1(rho) / rho2 in each cell", fontsize=8)
    save_figure(fig, path)


def shock_axis(a, level, report):
    def record(case, s):
        v, why = verdict(s)
        d, st = s.get("diagnostics", {}), s.get("stability", {})
        row = {"scheme": case["scheme"], "mach": case["mach"], "beta": case["beta"],
               "verdict": v, "why": "; ".join(why), "l1": d.get("l1_density", float("nan")),
               "plateau_error": d.get("plateau_error"), "overshoot": d.get("overshoot"),
               "energy_drift": st.get("energy_drift"),
               "divb_weighted": st.get("divb_error_weighted_max"),
               "min_separation": st.get("min_separation", {}).get("over_local_spacing"),
               "steps": s.get("steps"), "wall_seconds": s.get("wall_seconds"),
               "flags": case["flags"]}
        return row, (f"{case['scheme']} M {case['mach']:g}"
                     + ("" if case["beta"] is None else f" beta {case['beta']:g}")
                     + f": {v}" + (f" ({'; '.join(why)})" if why else ""))

    rows = run_axis(a, "shock", cases(level), run, record)
    write_csv(os.path.join(a.out, "map.csv"), rows)
    lines = ["## Shock tubes: Mach number against plasma beta", "",
             "Bounds: " + ", ".join(f"{k} {v:.3g}" for k, v in BOUNDS.items()) + ".", ""]
    draw_shock(rows, os.path.join(report, "stability_map_shock.png"))
    lines += ["![shock](stability_map_shock.png)", ""]
    for sch in sorted({r["scheme"] for r in rows}):
        counts = {v: sum(1 for r in rows if r["scheme"] == sch and r["verdict"] == v)
                  for v in ("stable", "degraded", "failed")}
        lines.append(f"- {sch}: {counts['stable']} stable, {counts['degraded']} degraded, "
                     f"{counts['failed']} failed.")
    return rows, lines + ["", READING, ""]
