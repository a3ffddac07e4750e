"""The Mach number and timestep axis: Sedov (3D) and the 2D hydro shock slab
over Mach number and the timestep factor C, per viscosity switch and, for
Sedov, per conduction setting."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from stability_map.common import (  # noqa: E402
    BOUNDS, CLUMPED_BELOW, VISCOSITY, first_words, paint_cells, run_axis, run_cached, save_figure,
    verdict_grid, write_csv,
)


TIMESTEP_READING = """What the timestep maps say. On Sedov every scheme holds to C = 0.5 at
every Mach number; from C = 0.7 the energy error passes 1 % (1.1-11 %; without
conduction at Mach 2 from 0.9), and at C = 1 every run with conduction stops
within two steps: conduction carries
more heat out of the blast's hot particles in one step than they hold (a
negative internal energy, hence no sound speed). Without conduction no run
stops up to C = 1 (energy error 1.5-3.6 % there). The viscosity switches do not move
this edge; the conduction settings do: price08 degrades from C = 0.5, const and
tp from 0.7. The late response of the evolved viscosity switches shows in the
slab instead: at Mach 10 and above, mm97, cd10 and tp let particles through the
front (closest pairs 0.007-0.096 of a spacing in 15 cells, also at C = 0.1;
the last picture below), where constant alpha keeps every pair above 0.24 at
every C. The slab at Mach 100 and 1000 stops at C = 0.7 for every switch yet holds
at 0.9 and 1: with global steps, or without conduction, the same cell holds.
A particle behind the front loses its energy to conduction within one of its
individual steps (measured: u = 783, du/dt = -8.2e6 over a step of 9.7e-5):
the Courant condition does not bound the explicit conduction step, and which
C lands a particle on a step long enough depends on the power-of-two levels.
SPH codes default to C = 0.3 for the signal speed and 0.25 for the force
(Price 2012); no published map of where Sedov or a slab fails was found."""


# Sedov: the shock's Mach number at t_end comes from the ambient pressure p0.
# R = 1.1517 (E t^2 / rho)^(1/5) (gamma 5/3), so the shock moves at
# U = 2 R / (5 t), and M = U / c0 with c0 = sqrt(gamma p0 / rho).
SEDOV_T_END, SEDOV_N, GAMMA = 0.05, 24, 5.0 / 3.0


def sedov_p0(mach):
    speed = 0.4 * 1.1517 * SEDOV_T_END ** 0.4 / SEDOV_T_END
    return (speed / mach) ** 2 / GAMMA


CONDUCTION = {"off": "--alpha-u 0", "price08": "--conductivity-switch price08",
              "tp": "--conductivity-switch tp"}


def timestep_cases(level):
    """Sedov (3D) and the 2D shock slab over Mach number and the timestep
    factor C (the Courant and the force factor both set to C), per viscosity
    switch with constant conduction (alpha_u = 1, the default), and for Sedov
    also per conduction setting with constant viscosity: the first Sedov runs
    showed that conduction, not viscosity, sets where a large C fails."""
    switches = {"smoke": ["const"], "quick": ["const", "mm97"]}.get(level, VISCOSITY)
    conduction = {"smoke": [], "quick": ["off"]}.get(level, list(CONDUCTION))
    machs = {"smoke": [1000], "quick": [2, 1000]}.get(level, [2, 10, 100, 1000])
    factors = {"smoke": [0.3, 1.0], "quick": [0.3, 0.7, 0.9, 1.0]}.get(
        level, [0.1, 0.3, 0.5, 0.7, 0.9, 1.0])
    schemes = [("sedov", f"visc-{v}", f"--viscosity-switch {v}") for v in switches]
    schemes += [("sedov", f"cond-{c}", CONDUCTION[c]) for c in conduction]
    if level != "smoke":
        schemes += [("slab", f"visc-{v}", f"--viscosity-switch {v}") for v in switches]
    out = []
    for prob, scheme, dissipation in schemes:
        for m in machs:
            for c in factors:
                steps = f"{dissipation} --courant {c:g} --force-factor {c:g}"
                flags = (f"--n {SEDOV_N} --p0 {sedov_p0(m):.4g} " + steps if prob == "sedov"
                         else f"--dim 2 --n 100 --perturbation 0.05 --mach {m:g} " + steps)
                out.append({"problem": prob, "scheme": scheme, "mach": m, "factor": c,
                            "flags": flags})
    return out


def run_timestep(bindir, outdir, case):
    app = "sph-sedov" if case["problem"] == "sedov" else "sph-shock-tube"
    folder = os.path.join(outdir, "runs", f"{case['problem']}-{case['scheme']}-M{case['mach']:g}"
                          f"-C{case['factor']:g}")
    return case, run_cached(os.path.join(bindir, app), folder, case["flags"]), folder


def timestep_verdict(s):
    """failed: the run stopped; degraded: the energy error above 1e-2 or the
    closest pair within 0.1 of a spacing (particles passing through each other
    at the shock); stable otherwise."""
    st = s.get("stability", {})
    if s.get("status") != "ok" or not st.get("finite", False):
        return "failed", first_words(s.get("error", s.get("status", "?")))
    bad = []
    if not st.get("energy_drift", 0) < BOUNDS["energy_drift"]:
        bad.append(f"energy {st['energy_drift']:.2g}")
    sep = st.get("min_separation", {}).get("over_local_spacing", 1.0)
    if not sep >= CLUMPED_BELOW:
        bad.append(f"closest pair {sep:.2g}")
    return ("degraded", "; ".join(bad)) if bad else ("stable", f"energy {st['energy_drift']:.1g}")


def draw_timestep(problem, rows, path):
    """One panel per scheme: Mach number (rows) against C (columns)."""
    schemes = [x for x in [f"visc-{v}" for v in VISCOSITY] + [f"cond-{c}" for c in CONDUCTION]
               if any(r["scheme"] == x for r in rows)]
    machs = sorted({r["mach"] for r in rows}, reverse=True)
    factors = sorted({r["factor"] for r in rows})
    code = {"stable": 0, "degraded": 1, "failed": 2}
    cols = min(4, len(schemes))
    nrows = (len(schemes) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, squeeze=False,
                             figsize=(cols * (0.62 * len(factors) + 0.9),
                                      nrows * (0.5 * len(machs) + 1.0) + 0.5))

    def text_of(c):
        if c["verdict"] == "failed":
            return f"stop\nstep {c['steps']}"
        return c["why"].replace("energy ", "E ").replace("closest pair ", "pair ").replace(
            "; ", "\n")

    for k, ax in enumerate(axes.flat):
        if k >= len(schemes):
            ax.axis("off")
            continue
        grid = verdict_grid([r for r in rows if r["scheme"] == schemes[k]], machs,
                            lambda r: r["mach"], factors, lambda r: r["factor"])
        paint_cells(ax, grid, lambda c: code[c["verdict"]], text_of, 5.5)
        ax.set_xticks(range(len(factors)), [f"{c:g}" for c in factors], fontsize=7)
        ax.set_yticks(range(len(machs)), [f"{m:g}" for m in machs], fontsize=7)
        ax.set_title(schemes[k].replace("visc-", "viscosity ").replace("cond-", "conduction "),
                     fontsize=8)
        if k % cols == 0:
            ax.set_ylabel("Mach number", fontsize=7)
        if k >= len(schemes) - cols:
            ax.set_xlabel("C (Courant = force factor)", fontsize=7)
    title = ("Sedov 3D, 24^3 to t = 0.05" if problem == "sedov"
             else "2D shock slab (100 x 16, perturbed 5 %), hydro")
    fig.suptitle(f"{title}: green stable, amber degraded (E: energy error; pair: closest pair "
                 "over the spacing), red stopped", fontsize=8)
    save_figure(fig, path)


def timestep_report(rows):
    lines = ["## Mach number and timestep factor", "",
             "Sedov: 24^3 particles to t = 0.05, the Mach number the shock has at the end "
             "(set by the ambient pressure); the slab: the 2D shock slab of the shock map, "
             "hydro. C sets both the Courant and the force factor (the defaults are 0.3 and "
             "0.25). Failed: the run stopped; degraded: the energy error above "
             f"{BOUNDS['energy_drift']:g} (the shock map's bound) or the closest pair within "
             f"{CLUMPED_BELOW:g} of a spacing; each cell gives the steps taken.", ""]
    for prob in ("sedov", "slab"):
        mine = [r for r in rows if r["problem"] == prob]
        if not mine:
            continue
        lines += [f"![{prob}](stability_map_timestep_{prob}.png)", ""]
        for scheme in [f"visc-{v}" for v in VISCOSITY] + [f"cond-{c}" for c in CONDUCTION]:
            cells = [r for r in mine if r["scheme"] == scheme]
            if cells:
                lines.append(f"- {prob}, {scheme}: " + timestep_edge(cells) + ".")
        lines.append("")
    return lines + [TIMESTEP_READING, ""]


def timestep_edge(cells):
    """Per Mach number, the largest C that holds and the first that does not."""
    parts = []
    for m in sorted({r["mach"] for r in cells}):
        row = sorted((r for r in cells if r["mach"] == m), key=lambda r: r["factor"])
        bad = [r for r in row if r["verdict"] != "stable"]
        if not bad:
            parts.append(f"Mach {m:g} holds to C = {row[-1]['factor']:g}")
            continue
        held = [r for r in row if r["factor"] < bad[0]["factor"]]
        fails = [r for r in row if r["verdict"] == "failed"]
        parts.append(f"Mach {m:g} " + (f"holds to C = {held[-1]['factor']:g}, " if held else "")
                     + f"{bad[0]['verdict']} from {bad[0]['factor']:g} ({bad[0]['why']})"
                     + (f", stops from {fails[0]['factor']:g}" if fails and fails[0] is not
                        bad[0] else ""))
    return "; ".join(parts)


def timestep_axis(a, level, report):
    def record(case, s, folder):
        v, why = timestep_verdict(s)
        st = s.get("stability", {})
        row = {"problem": case["problem"], "scheme": case["scheme"], "mach": case["mach"],
               "factor": case["factor"], "verdict": v, "why": why, "steps": s.get("steps"),
               "energy_drift": st.get("energy_drift"),
               "min_separation": st.get("min_separation", {}).get("over_local_spacing"),
               "wall_seconds": s.get("wall_seconds"), "flags": case["flags"]}
        return row, (f"{case['problem']} {case['scheme']} M {case['mach']:g} C "
                     f"{case['factor']:g}: {v} ({why})")

    rows = run_axis(a, "timestep", timestep_cases(level), run_timestep, record)
    write_csv(os.path.join(a.out, "timestep_map.csv"), rows)
    for prob in sorted({r["problem"] for r in rows}):
        draw_timestep(prob, [r for r in rows if r["problem"] == prob],
                      os.path.join(report, f"stability_map_timestep_{prob}.png"))
    return rows, timestep_report(rows)
