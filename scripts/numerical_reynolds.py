#!/usr/bin/python3
"""Each resistivity switch's numerical magnetic Reynolds number in driven
turbulence, from the dynamo's growth rate, and the viscosity's numerical
Reynolds number from the kinetic energy balance.

usage: numerical_reynolds.py --explicit RUN [RUN ...] --switch LABEL=RUN [...]
                             [--window 2 16] [--every 2] [--table MD] [--output PNG]
                             [--nu-check RUN --nu-window 2 6] [--compare RUN [RUN ...]]
                             [--explicit-label TEXT] [--compare-label TEXT]

RUN is an sph-turbulence run folder (energy.csv, summary.json and, for the
viscosity, snapshots), or a prefix P with P-energy.csv and P-summary.json
beside it (the files kept in docs/results/dynamo).

The rules, set before the runs:
  growth rate  the least-squares slope of ln(E_mag/E_kin) per T over the same
               window for every run (default 2-16 T, inside the exponential
               phase of every 32^3 run); its uncertainty is the spread of the
               window's four quarters' slopes (standard deviation / 2).
  eta_num      --explicit runs have alpha_B = 0 and an explicit Ohmic eta; a
               switch's eta_num is the eta at which their growth rate equals
               the switch's, linear in ln eta between the two runs that
               bracket it (not extrapolated: "< eta_min" where the switch
               grows faster than every explicit run, "> eta_max" where slower);
               in brackets, the range that the switch's rate +- its
               uncertainty gives on the same curve, and Rm_num's with it.
  Rm_num       v_rms L / eta_num with L = 1/2, the driving scale (the forcing
               peaks at k = 2 in the unit box), and v_rms the rms Mach number
               times c_s over the window.
  nu_num       the kinetic energy balance of the driven steady state: the
               driving's power eps (less dE_kin/dt) is what the scheme
               dissipates, and a shear viscosity nu would dissipate
               nu <|curl v|^2 + (4/3)(div v)^2> per unit mass, so nu_num =
               eps / <|curl v|^2 + (4/3)(div v)^2>, the mass-weighted mean
               over the window's snapshots (every --every T), with curl v and
               div v the SPH estimates (cubic kernel, the runs' own h). It
               counts the shocks' dissipation, where most of a Mach 10 flow's
               goes, and the kernel-scale gradients of the estimate, so it is
               the viscosity of a fluid that loses energy at the same rate
               with the same resolved gradients.
  Re_num       v_rms L / nu_num; Pm_num = Rm_num / Re_num.
  one family   the --explicit runs must agree on every parameter but eta and
               the run controls (a run with cleaning subcycles among runs
               without them would bend the curve); --compare takes a second
               such family (say, the same etas without subcycles), tabulated
               and drawn beside the first but not used for eta_num.
  --nu-check   a run with an explicit --nu: the same energy balance over
               --nu-window (snapshots every T) must give at least that nu
               (the explicit term dissipates nu <...> and the artificial
               viscosity adds to it).
"""

import argparse
import csv
import glob
import json
import math
import os

import h5py
import numpy as np
from scipy.spatial import cKDTree

DRIVING_SCALE = 0.5
# Parameters that change how a run is driven from outside, not its physics
# (sph-turbulence --restart lets these change).
RUN_CONTROLS = {"out", "threads", "schedule", "t-end", "dt-out", "max-snapshots", "max-steps",
                "checkpoint-every", "checkpoint-dt", "divb-limit", "quiet", "no-plot",
                "no-snapshots", "timestep-bins", "trace", "graph-json", "describe", "restart"}


def paths(run):
    if os.path.isdir(run):
        return os.path.join(run, "energy.csv"), os.path.join(run, "summary.json"), run
    return run + "-energy.csv", run + "-summary.json", None


def read(run):
    energy, summary_path, folder = paths(run)
    summary = json.load(open(summary_path))
    params = summary["parameters"]
    turnover = 1.0 / (2 * float(params["mach"]) * float(params["sound-speed"]))
    with open(energy) as f:
        rows = list(csv.DictReader(f))
    col = {k: np.array([float(r[k]) for r in rows]) for k in
           ("time", "kinetic", "emag_over_ekin", "mach_rms", "driving_power")}
    return {"run": run, "folder": folder, "params": params, "turnover": turnover,
            "t": col["time"] / turnover, **col}


def growth_rate(r, window):
    t0, t1 = window
    use = (r["t"] >= t0) & (r["t"] <= t1) & (r["emag_over_ekin"] > 0)
    tt, yy = r["t"][use], np.log(r["emag_over_ekin"][use])
    if len(tt) < 8 or tt[-1] - tt[0] < 0.9 * (t1 - t0):
        raise SystemExit(f"numerical_reynolds.py: {r['run']} does not cover {t0}-{t1} T "
                         f"(it reaches {r['t'][-1]:.1f} T)")
    rate = np.polyfit(tt, yy, 1)[0]
    edges = np.linspace(t0, t1, 5)
    quarters = [np.polyfit(tt[(tt >= a) & (tt <= b)], yy[(tt >= a) & (tt <= b)], 1)[0]
                for a, b in zip(edges[:-1], edges[1:])]
    return float(rate), float(np.std(quarters, ddof=1) / 2)


def v_rms(r, window):
    use = (r["t"] >= window[0]) & (r["t"] <= window[1])
    return float(np.mean(r["mach_rms"][use])) * float(r["params"]["sound-speed"])


def eta_at_rate(explicit, rate):
    """eta at which the explicit runs' rate (decreasing with eta) equals rate, as
    (eta, bound) with bound "<", ">" or "" (interpolated)."""
    pts = sorted((e, g) for e, g in explicit if e > 0)
    if rate >= pts[0][1]:
        return pts[0][0], "<"
    if rate <= pts[-1][1]:
        return pts[-1][0], ">"
    for (e0, g0), (e1, g1) in zip(pts[:-1], pts[1:]):
        if g1 <= rate <= g0 or g0 <= rate <= g1:
            f = (rate - g0) / (g1 - g0) if g1 != g0 else 0.5
            return math.exp(math.log(e0) + f * (math.log(e1) - math.log(e0))), ""
    return float("nan"), "?"  # the rates are not monotonic in eta


def read_family(runs, option, window):
    """The explicit runs of one family, sorted by eta, after checking that each
    is an alpha_B = 0 run and that they differ only in eta."""
    family, first = [], None
    for run in runs:
        r = read(run)
        if float(r["params"].get("alpha-b", 1)) != 0 or r["params"]["resistivity-switch"] != "const":
            raise SystemExit(f"numerical_reynolds.py: {run} is not an alpha_B = 0 run "
                             "(--resistivity-switch const --alpha-b 0)")
        if first is None:
            first = r
        for key in sorted(set(r["params"]) | set(first["params"])):
            if key in RUN_CONTROLS or key == "eta":
                continue
            a, b = first["params"].get(key), r["params"].get(key)
            if a != b:
                raise SystemExit(f"numerical_reynolds.py: the {option} runs differ in --{key} "
                                 f"({first['run']}: {a}, {run}: {b}); one family may differ "
                                 "only in --eta")
        rate, err = growth_rate(r, window)
        family.append({"eta": float(r["params"]["eta"]), "rate": rate, "err": err,
                       "v_rms": v_rms(r, window), "params": r["params"]})
    return sorted(family, key=lambda e: e["eta"])


def family_label(family):
    """What sets a family apart in a legend: its cleaning subcycles and steps."""
    p = family[0]["params"]
    return (f"{p.get('clean-subcycles', '0')} cleaning subcycles, "
            f"{p.get('timesteps', 'global')} steps")


FLIP = {"<": ">", ">": "<", "": "", "?": "?"}  # eta's bound as Rm's (Rm ~ 1/eta)


def bounded(value, bound, digits=".3g"):
    """A value as text with its bound from eta_at_rate: "< x", "> x", "x" or "?"."""
    if bound == "?":
        return "?"
    return f"{bound} {value:{digits}}" if bound else f"{value:{digits}}"


def range_ends(curve, rate, err, v_rms_value):
    """eta_num's range from the switch's rate +- err on the same curve, and Rm's,
    as text; an end outside the explicit runs' span is the span's end with < or >."""
    low, low_bound = eta_at_rate(curve, rate + err)  # faster growth: less eta
    high, high_bound = eta_at_rate(curve, rate - err)
    eta = f"{bounded(low, low_bound)} to {bounded(high, high_bound)}"
    rm = (f"{bounded(v_rms_value * DRIVING_SCALE / high, FLIP[high_bound], '.0f')} to "
          f"{bounded(v_rms_value * DRIVING_SCALE / low, FLIP[low_bound], '.0f')}")
    return eta, rm


def cubic_gradient(q):
    """dW/dq of the M4 cubic spline in 3D over h^4 (support 2h): sigma = 1/pi."""
    return np.where(q < 1, -3 * q + 2.25 * q * q,
                    np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0)) / math.pi


def dissipation_norm(snapshot):
    """The mass-weighted <|curl v|^2 + (4/3) (div v)^2> of an SPH snapshot
    (periodic unit box), with (grad v)_i = sum_j m_j (v_j - v_i) grad_i W_ij(h_i) / rho_i."""
    with h5py.File(snapshot, "r") as f:
        g = f["PartType0"]
        x, v = g["Coordinates"][:], g["Velocities"][:]
        m, rho, h = g["Masses"][:], g["Densities"][:], g["SmoothingLengths"][:]
        box = float(f["Header"].attrs["BoxSize"][0])
    tree = cKDTree(x % box, boxsize=box)
    neighbours = tree.query_ball_point(x % box, 2 * h, return_sorted=False)
    i = np.repeat(np.arange(len(x)), [len(n) for n in neighbours])
    j = np.concatenate(neighbours)
    keep = i != j
    i, j = i[keep], j[keep]
    dx = x[i] - x[j]
    dx -= box * np.round(dx / box)
    r = np.sqrt((dx * dx).sum(1))
    w = m[j] * cubic_gradient(r / h[i]) / h[i] ** 4 / (r * rho[i])  # grad_i W = w' dx / r
    grad = np.zeros((len(x), 3, 3))  # grad[i, a, b] = d v_a / d x_b
    for a in range(3):
        for b in range(3):
            grad[:, a, b] = np.bincount(i, weights=w * (v[j, a] - v[i, a]) * dx[:, b],
                                        minlength=len(x))
    div = grad[:, 0, 0] + grad[:, 1, 1] + grad[:, 2, 2]
    curl = np.stack([grad[:, 2, 1] - grad[:, 1, 2], grad[:, 0, 2] - grad[:, 2, 0],
                     grad[:, 1, 0] - grad[:, 0, 1]], 1)
    density = (curl * curl).sum(1) + 4.0 / 3.0 * div * div
    return float((m * density).sum() / m.sum())


def total_mass(snapshot):
    with h5py.File(snapshot, "r") as f:
        return float(f["PartType0"]["Masses"][:].sum())


def snapshot_times(folder):
    out = []
    for path in sorted(glob.glob(os.path.join(folder, "snapshot_*.hdf5"))):
        with h5py.File(path, "r") as f:
            out.append((float(f["Header"].attrs["Time"][0]), path))
    return out


def nu_num(r, window, every):
    """(nu_num, its spread over the snapshots, how many) or None without snapshots."""
    if not r["folder"]:
        return None
    snaps = [(t / r["turnover"], p) for t, p in snapshot_times(r["folder"])]
    chosen, last = [], -1e9
    for t, p in snaps:
        if window[0] <= t <= window[1] and t - last >= every - 1e-9:
            chosen.append((t, p))
            last = t
    if not chosen:
        return None
    use = (r["t"] >= window[0]) & (r["t"] <= window[1])
    t_phys = r["time"][use]
    eps = float(np.mean(r["driving_power"][use]))
    eps -= float(np.polyfit(t_phys, r["kinetic"][use], 1)[0])  # less dE_kin/dt
    eps /= total_mass(chosen[0][1])  # energy.csv holds the box's power; nu needs it per unit mass
    values = [eps / dissipation_norm(p) for _, p in chosen]
    return float(np.mean(values)), float(np.std(values)), len(values), eps


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--explicit", nargs="+", required=True, help="alpha_B = 0 runs with --eta")
    ap.add_argument("--switch", nargs="+", required=True, help="LABEL=RUN")
    ap.add_argument("--window", nargs=2, type=float, default=[2.0, 16.0])
    ap.add_argument("--every", type=float, default=2.0, help="T between the snapshots used")
    ap.add_argument("--table", help="write the markdown tables here")
    ap.add_argument("--output", help="the growth rate against eta (PNG)")
    ap.add_argument("--nu-check", help="a run with an explicit --nu and snapshots")
    ap.add_argument("--nu-window", nargs=2, type=float, default=[2.0, 6.0])
    ap.add_argument("--compare", nargs="+", help="a second family of alpha_B = 0 runs, shown "
                    "beside --explicit but not used for eta_num")
    ap.add_argument("--explicit-label", help="what sets the --explicit family apart (default: "
                    "its cleaning subcycles and timesteps)")
    ap.add_argument("--compare-label", help="the same for the --compare family")
    args = ap.parse_args()
    window = tuple(args.window)
    check_lines = []
    if args.nu_check:
        r = read(args.nu_check)
        nu = nu_num(r, tuple(args.nu_window), 1.0)
        if not nu:
            raise SystemExit(f"numerical_reynolds.py: {args.nu_check} has no snapshots in "
                             f"{args.nu_window[0]:g}-{args.nu_window[1]:g} T")
        explicit_nu = float(r["params"].get("nu", 0))
        check_lines = ["", f"Check of the energy balance: a run with explicit nu = {explicit_nu:g} "
                       f"(and {r['params'].get('viscosity-switch')} viscosity) over "
                       f"{args.nu_window[0]:g}-{args.nu_window[1]:g} T gives nu = {nu[0]:.3g} "
                       f"+- {nu[1]:.1g} ({nu[2]} snapshots, eps = {nu[3]:.4g}), "
                       f"{nu[0] / explicit_nu:.2f} times the explicit nu."]

    explicit = read_family(args.explicit, "--explicit", window)
    compare = read_family(args.compare, "--compare", window) if args.compare else []
    explicit_label = args.explicit_label or family_label(explicit)
    compare_label = args.compare_label or (family_label(compare) if compare else "")
    curve = [(e["eta"], e["rate"]) for e in explicit]

    lines = [f"Growth rate of E_mag/E_kin per T over {window[0]:g}-{window[1]:g} T "
             f"(uncertainty: the spread of its quarters); L = {DRIVING_SCALE}.", "",
             "| explicit run (alpha_B = 0) | eta | growth rate per T | v_rms | Rm = v_rms L / eta |",
             "|---|---|---|---|---|"]
    for family, label in ((explicit, explicit_label), (compare, f"{compare_label} (--compare)")):
        for e in family:
            rm = f"{e['v_rms'] * DRIVING_SCALE / e['eta']:.0f}" if e["eta"] > 0 else "-"
            lines.append(f"| eta = {e['eta']:g}, {label} | {e['eta']:g} | "
                         f"{e['rate']:.3f} +- {e['err']:.3f} | {e['v_rms']:.2f} | {rm} |")
    lines += ["", "| switch | growth rate per T | eta_num | Rm_num | nu_num (snapshots) | "
              "Re_num | Pm_num |", "|---|---|---|---|---|---|---|"]
    results = []
    for spec in args.switch:
        label, run = spec.rsplit("=", 1)
        r = read(run)
        rate, err = growth_rate(r, window)
        eta, bound = eta_at_rate(curve, rate)
        vr = v_rms(r, window)
        rm = vr * DRIVING_SCALE / eta
        rm_text = bounded(rm, FLIP[bound], ".0f")
        eta_text = bounded(eta, bound, "g" if bound else ".3g")
        if bound == "":
            eta_range, rm_range = range_ends(curve, rate, err, vr)
            eta_text += f" ({eta_range})"
            rm_text += f" ({rm_range})"
        nu = nu_num(r, window, args.every)
        if nu:
            re = vr * DRIVING_SCALE / nu[0]
            nu_text, re_text = f"{nu[0]:.3g} +- {nu[1]:.1g} ({nu[2]})", f"{re:.0f}"
            pm_text = bounded(rm / re, FLIP[bound], ".2g")
        else:
            nu_text = re_text = pm_text = "-"
        lines.append(f"| {label} | {rate:.3f} +- {err:.3f} | {eta_text} | {rm_text} | "
                     f"{nu_text} | {re_text} | {pm_text} |")
        results.append((label, rate, err))
        print(lines[-1])
    text = "\n".join(lines + check_lines) + "\n"
    print(text)
    if args.table:
        with open(args.table, "w") as f:
            f.write(text)
    if args.output:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        pos = [e for e in explicit if e["eta"] > 0]
        ax.errorbar([e["eta"] for e in pos], [e["rate"] for e in pos],
                    yerr=[e["err"] for e in pos], fmt="ko-",
                    label=f"alpha_B = 0, explicit eta ({explicit_label})")
        if compare:
            other = [e for e in compare if e["eta"] > 0]
            ax.errorbar([e["eta"] * 1.04 for e in other], [e["rate"] for e in other],
                        yerr=[e["err"] for e in other], fmt="s--", color="0.5", mfc="none",
                        label=f"alpha_B = 0, explicit eta ({compare_label})")
        for e in explicit:
            if e["eta"] == 0:
                ax.axhline(e["rate"], color="k", ls=":", label="alpha_B = 0, eta = 0")
        right = max([e["eta"] for e in pos + compare if e["eta"] > 0] or [1.0])
        for k, (label, rate, err) in enumerate(results):
            # the switch's rate across the plot, its uncertainty as a bar beside the curve
            ax.axhline(rate, color=f"C{k}", lw=1, label=f"{label} ({rate:.2f} +- {err:.2f})")
            ax.errorbar([right * (1.3 + 0.15 * k)], [rate], yerr=[err], fmt="o", color=f"C{k}",
                        capsize=3)
        # The rates themselves set the range: a switch with a wide spread
        # (pm05) keeps its bar, clipped, without squashing the curve.
        rates = [e["rate"] for e in explicit + compare] + [r for _, r, _ in results]
        ax.set_ylim(max(0.0, min(rates) - 0.2), max(rates) + 0.2)
        ax.set_xscale("log")
        ax.set_xlabel("explicit eta")
        ax.set_ylabel(f"growth rate of E_mag/E_kin per T ({window[0]:g}-{window[1]:g} T)")
        ax.set_title("Each switch's numerical resistivity: the eta that grows alike")
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.output, dpi=110)


if __name__ == "__main__":
    main()
