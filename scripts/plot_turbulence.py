#!/usr/bin/python3
"""Driven isothermal MHD turbulence plots from a run folder: SPH-rendered
column density and column B_x maps, E_mag/E_kin and rms Mach against t/T, and
the volume-weighted density PDF with its log-normal fit.

usage: plot_turbulence.py --dir OUT --turnover T [--title TITLE] [--pixels 256]
                          [--fit RATE T0 T1 LOGAMP]
       plot_turbulence.py --compare DIR ... [--labels L ...] --time t --output PNG
                          [--turnover T] [--pixels 256] [--title TITLE]

Single run (--dir): writes OUT/turbulence_maps.png, OUT/magnetic_growth.png
(MHD runs only), OUT/density_pdf.png and OUT/density_pdf.json. --fit is the
app's fit ln(E_mag/E_kin) = LOGAMP + RATE t/T over T0 <= t/T <= T1.
Compare (--compare): column B_x maps of several runs side by side, each from
the snapshot nearest to --time (code time, the snapshots' Header/Time), on one
symmetric colour scale.

The maps are SPH renderings (project()): every particle's kernel is
integrated along the line of sight, using the cubic M4 spline with support
SmoothingLength whatever the run's kernel was (as yt renders SPH data); each
particle deposits exactly its m/rho A, so a column density map integrates to
the total mass. project() can be imported from other scripts.
"""
import argparse
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
import matplotlib.ticker  # noqa: E402

# Elements (particles x stencil pixels) handled at once; about 8 float64 or
# int64 arrays of this size live together, so ~200 MB.
CHUNK_ELEMENTS = 3_000_000
TABLE_POINTS = 1000


# --------------------------------------------------------------------------
# The line-of-sight integral of the cubic M4 kernel
# --------------------------------------------------------------------------

def cubic_m4(q):
    """3D cubic M4 spline of support H, as a function of q = r / H, times H^3."""
    w = np.where(q < 0.5, 1 - 6 * q**2 + 6 * q**3, 2 * np.clip(1 - q, 0, None) ** 3)
    return 8 / np.pi * w


def column_kernel_table(points=TABLE_POINTS, quadrature=4000):
    """F on a uniform grid in Q^2 = (R/H)^2 in [0, 1], with
    W_col(R, H) = F(R/H) / H^2 = int W(sqrt(R^2 + z^2), H) dz, normalised so
    that int W_col d^2R = 1. Tabulated in Q^2 so that a lookup needs no sqrt;
    one zero is appended so that a linear lookup at Q^2 = 1 stays in range."""
    q2 = np.linspace(0, 1, points)
    # z from 0 to sqrt(1 - Q^2) on a fixed fraction grid; the integrand is even in z.
    frac = np.linspace(0, 1, quadrature)
    zmax = np.sqrt(1 - q2)
    z = zmax[:, None] * frac[None, :]
    f = 2 * np.trapz(cubic_m4(np.sqrt(q2[:, None] + z**2)), z, axis=1)
    # Normalise: int F 2 pi Q dQ = pi int F d(Q^2).
    f /= np.pi * np.trapz(f, q2)
    return np.append(f, 0.0)


COLUMN_TABLE = column_kernel_table()


def column_kernel(q2):
    """F(Q) looked up at Q^2 (any shape); zero for Q >= 1."""
    t = np.minimum(q2, 1.0) * (TABLE_POINTS - 1)
    k = t.astype(np.int64)
    frac = t - k
    return COLUMN_TABLE[k] + frac * (COLUMN_TABLE[k + 1] - COLUMN_TABLE[k])


# --------------------------------------------------------------------------
# Snapshots and the projection
# --------------------------------------------------------------------------

def read_snapshot(path):
    """The fields the plots need, as a dict (also the array form project() takes)."""
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        snap = {
            "Coordinates": g["Coordinates"][:],
            "Masses": g["Masses"][:],
            "Densities": g["Densities"][:],
            "SmoothingLength": g["SmoothingLength"][:],
            "BoxSize": np.asarray(f["Header"].attrs["BoxSize"], dtype=float),
            "Time": float(np.atleast_1d(f["Header"].attrs["Time"])[0]),
            "path": path,
        }
        if "Velocities" in g:
            snap["Velocities"] = g["Velocities"][:]
        if "MagneticFluxDensities" in g:
            snap["MagneticFluxDensities"] = g["MagneticFluxDensities"][:]
        dim = f["Header"].attrs.get("Dimension")
        if dim is not None and int(np.atleast_1d(dim)[0]) != 3:
            raise ValueError(f"{path}: Dimension {int(np.atleast_1d(dim)[0])}, "
                             "plot_turbulence projects 3D snapshots only")
    return snap


def lower_corner(snap):
    """The box's lower corner: -L/2 where particles sit at negative
    coordinates (the turbulence box is centred on 0), else 0."""
    if "lower" in snap:
        return np.asarray(snap["lower"], dtype=float)
    box = np.asarray(snap["BoxSize"], dtype=float)
    return np.where(snap["Coordinates"].min(axis=0) < 0, -0.5 * box, 0.0)


def image_axes(axis):
    """(horizontal, vertical) axes of a projection along axis, as yt orders them."""
    return {0: (1, 2), 1: (2, 0), 2: (0, 1)}[axis]


def map_extent(snap, axis=2):
    """imshow extent [left, right, bottom, top] of project()'s map."""
    i, j = image_axes(axis)
    lo, box = lower_corner(snap), np.asarray(snap["BoxSize"], dtype=float)
    return [lo[i], lo[i] + box[i], lo[j], lo[j] + box[j]]


QUANTITY_COMPONENTS = {"Bx": ("MagneticFluxDensities", 0), "By": ("MagneticFluxDensities", 1),
                       "Bz": ("MagneticFluxDensities", 2), "vx": ("Velocities", 0),
                       "vy": ("Velocities", 1), "vz": ("Velocities", 2)}


def particle_integrals(snap, quantity):
    """m_b / rho_b * A_b: what each particle deposits into the column of A."""
    m, rho = snap["Masses"], snap["Densities"]
    if isinstance(quantity, str):
        if quantity == "density":
            return np.asarray(m, dtype=float)  # A = rho
        if quantity not in QUANTITY_COMPONENTS:
            raise ValueError(f"unknown quantity {quantity!r}; use density, "
                             f"{', '.join(QUANTITY_COMPONENTS)} or an array")
        name, column = QUANTITY_COMPONENTS[quantity]
        if name not in snap:
            raise ValueError(f"{snap.get('path', 'snapshot')} has no {name}")
        values = snap[name][:, column]
    else:
        values = np.asarray(quantity, dtype=float)
    return m / rho * values


def project(path_or_arrays, quantity, axis=2, pixels=256):
    """Column integral of quantity along axis on a pixels x pixels map
    (map[row, col], row = vertical axis, for imshow(origin='lower')):
    sum_b (m_b / rho_b) A_b W_col(R_b, H_b), periodic, with H_b =
    SmoothingLength (the support radius) and the cubic M4 kernel.

    path_or_arrays: a snapshot file or a dict with Coordinates, Masses,
    Densities, SmoothingLength, BoxSize (optionally lower, the box's lower
    corner). quantity: 'density' (the column density), 'Bx', 'By', 'Bz',
    'vx', 'vy', 'vz', or an array of A_b.

    Each particle's weights at the pixel centres are rescaled to sum to its
    m_b A_b / rho_b over the pixel area, so the map integrates exactly to
    sum_b m_b A_b / rho_b even where H_b is below a pixel; a particle whose
    kernel covers no pixel centre goes wholly to the pixel that holds it."""
    snap = path_or_arrays if isinstance(path_or_arrays, dict) else read_snapshot(path_or_arrays)
    integrals = particle_integrals(snap, quantity)
    i, j = image_axes(axis)
    box = np.asarray(snap["BoxSize"], dtype=float)
    lo = lower_corner(snap)
    pos = np.asarray(snap["Coordinates"], dtype=float)
    # positions and support radii in pixel units, positions wrapped into the box
    u = np.mod(pos[:, i] - lo[i], box[i]) * (pixels / box[i])
    v = np.mod(pos[:, j] - lo[j], box[j]) * (pixels / box[j])
    H = np.asarray(snap["SmoothingLength"], dtype=float)
    hu, hv = H * (pixels / box[i]), H * (pixels / box[j])
    pixel_area = (box[i] / pixels) * (box[j] / pixels)

    image = np.zeros(pixels * pixels)
    # A pixel centre lies at most half a pixel from the holding pixel's centre
    # along each axis, so offsets up to floor(h + 1/2) reach every centre
    # within the support.
    radius = np.floor(np.maximum(hu, hv) + 0.5).astype(np.int64)
    order = np.argsort(radius, kind="stable")
    bounds = np.flatnonzero(np.diff(radius[order])) + 1
    for group in np.split(order, bounds):
        r = int(radius[group[0]])
        per_chunk = max(1, CHUNK_ELEMENTS // (2 * r + 1) ** 2)
        for start in range(0, len(group), per_chunk):
            sel = group[start:start + per_chunk]
            image += deposit(u[sel], v[sel], hu[sel], hv[sel], integrals[sel], r, pixels,
                             pixel_area)
    return image.reshape(pixels, pixels)


def deposit(u, v, hu, hv, integrals, r, pixels, pixel_area):
    """Flattened map of particles sharing the stencil radius r (pixels)."""
    offsets = np.arange(-r, r + 1)
    iu, iv = np.floor(u).astype(np.int64), np.floor(v).astype(np.int64)
    # distances in units of H from each particle to the stencil's pixel centres
    xu2 = (((iu + 0.5 - u)[:, None] + offsets[None, :]) / hu[:, None]) ** 2
    xv2 = (((iv + 0.5 - v)[:, None] + offsets[None, :]) / hv[:, None]) ** 2
    weights = column_kernel(xv2[:, :, None] + xu2[:, None, :])  # (n, rows, cols)
    sampled = weights.sum(axis=(1, 2))
    covered = sampled > 0
    scale = np.where(covered, integrals / (np.where(covered, sampled, 1) * pixel_area), 0)
    weights *= scale[:, None, None]
    cols = (iu[:, None] + offsets[None, :]) % pixels
    rows = (iv[:, None] + offsets[None, :]) % pixels
    index = rows[:, :, None] * pixels + cols[:, None, :]
    image = np.bincount(index.ravel(), weights.ravel(), minlength=pixels * pixels)
    if not covered.all():
        holder = (iv[~covered] % pixels) * pixels + iu[~covered] % pixels
        image += np.bincount(holder, integrals[~covered] / pixel_area,
                             minlength=pixels * pixels)
    return image


# --------------------------------------------------------------------------
# Run folders
# --------------------------------------------------------------------------

def snapshot_times(folder):
    """[(time, path)] of the folder's snapshots, in time order."""
    out = []
    for path in sorted(glob.glob(os.path.join(folder, "snapshot_*.hdf5"))):
        with h5py.File(path, "r") as f:
            out.append((float(np.atleast_1d(f["Header"].attrs["Time"])[0]), path))
    return sorted(out)


def read_energy(folder):
    """energy.csv as a structured array, or None (with a message)."""
    path = os.path.join(folder, "energy.csv")
    try:
        d = np.genfromtxt(path, delimiter=",", names=True)
    except (OSError, ValueError) as e:
        print(f"plot_turbulence: cannot read {path}: {e}", file=sys.stderr)
        return None
    if d.dtype.names is None or "time" not in d.dtype.names or d.size == 0:
        print(f"plot_turbulence: {path} has no time column or no rows", file=sys.stderr)
        return None
    return np.atleast_1d(d)


def has_column(data, name):
    return data is not None and name in data.dtype.names


def save_atomically(fig, path, **kwargs):
    """savefig to a temporary name in the same folder, then rename: a reader
    never sees half a PNG."""
    tmp = os.path.join(os.path.dirname(os.path.abspath(path)),
                       f".{os.path.basename(path)}.{os.getpid()}.tmp")
    fig.savefig(tmp, format="png", **kwargs)
    os.replace(tmp, path)
    plt.close(fig)
    print(f"plot_turbulence: wrote {path}")


def write_json_atomically(data, path):
    tmp = os.path.join(os.path.dirname(os.path.abspath(path)),
                       f".{os.path.basename(path)}.{os.getpid()}.tmp")
    with open(tmp, "w") as f:
        json.dump(data, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)
    print(f"plot_turbulence: wrote {path}")


# --------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------

def show_column_density(fig, ax, image, extent, title):
    positive = image[image > 0]
    hi = positive.max() if positive.size else 1.0
    lo = max(positive.min(), hi * 1e-4) if positive.size else hi * 1e-4
    im = ax.imshow(np.maximum(image, lo), origin="lower", extent=extent, cmap="magma",
                   norm=LogNorm(vmin=lo, vmax=hi), interpolation="nearest")
    # label the minor ticks too: the range is often under a decade
    bar = fig.colorbar(im, ax=ax, shrink=0.85, label=r"$\int \rho\,dz$")
    bar.ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%.2g"))
    bar.ax.yaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%.2g"))
    label_map(ax, title)


def show_column_bx(fig, ax, image, extent, title, limit=None, colorbar=True):
    limit = limit if limit is not None else np.abs(image).max()
    limit = limit if limit > 0 else 1.0
    im = ax.imshow(image, origin="lower", extent=extent, cmap="RdBu_r", vmin=-limit,
                   vmax=limit, interpolation="nearest")
    if colorbar:
        fig.colorbar(im, ax=ax, shrink=0.85, label=r"$\int B_x\,dz$")
    label_map(ax, title)
    return im


def label_map(ax, title):
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_aspect("equal")


def map_snapshots(snaps, turnover):
    """The snapshot nearest t = 2T (when it is not the last) and the last one."""
    last = snaps[-1]
    near_2T = min(snaps, key=lambda s: abs(s[0] - 2 * turnover))
    return [near_2T, last] if near_2T[1] != last[1] else [last]


def plot_maps(folder, title, turnover, pixels):
    snaps = snapshot_times(folder)
    if not snaps:
        print(f"plot_turbulence: no snapshots in {folder}; skipping the maps", file=sys.stderr)
        return
    chosen = [read_snapshot(p) for _, p in map_snapshots(snaps, turnover)]
    magnetic = all("MagneticFluxDensities" in s for s in chosen)
    cols = 2 if magnetic else 1
    fig, axes = plt.subplots(len(chosen), cols, figsize=(5.4 * cols, 4.8 * len(chosen) + 0.4),
                             squeeze=False)
    for row, snap in zip(axes, chosen):
        when = f"t/T = {snap['Time'] / turnover:.2f}"
        extent = map_extent(snap)
        show_column_density(fig, row[0], project(snap, "density", pixels=pixels), extent,
                            f"column density, {when}")
        if magnetic:
            show_column_bx(fig, row[1], project(snap, "Bx", pixels=pixels), extent,
                           f"column $B_x$, {when}")
    fig.suptitle(f"{title}: projections along z ({pixels}$^2$, SPH kernel)")
    fig.tight_layout()
    save_atomically(fig, os.path.join(folder, "turbulence_maps.png"), dpi=100)


def plot_growth(folder, title, turnover, fit):
    data = read_energy(folder)
    if not (has_column(data, "magnetic") and has_column(data, "kinetic")):
        print("plot_turbulence: no magnetic or kinetic column in energy.csv; "
              "skipping magnetic_growth.png")
        return
    tau = data["time"] / turnover
    panels = [growth_panel]
    panels += [p for p, cols in ((mach_panel, ["mach_rms"]),
                                 (divb_panel, ["divb_error_mean", "divb_error_max"]),
                                 (alpha_panel, ["alpha_b_mean", "alpha_b_max"]))
               if any(has_column(data, c) for c in cols)]
    cols = 2 if len(panels) > 1 else 1
    rows = (len(panels) + 1) // 2
    fig, axes = plt.subplots(rows, cols, figsize=(6 * cols, 4 * rows), squeeze=False)
    for ax, panel in zip(axes.ravel(), panels):
        panel(ax, data, tau, fit)
        ax.set_xlabel("t / T")
        ax.grid(alpha=0.3, which="both")
    for ax in axes.ravel()[len(panels):]:
        ax.axis("off")
    fig.suptitle(title)
    fig.tight_layout()
    save_atomically(fig, os.path.join(folder, "magnetic_growth.png"), dpi=100)


def growth_panel(ax, data, tau, fit):
    ok = (data["kinetic"] > 0) & (data["magnetic"] > 0)  # E_kin = 0 at a start from rest
    ax.semilogy(tau[ok], data["magnetic"][ok] / data["kinetic"][ok], lw=1.3,
                label=r"$E_{\rm mag}/E_{\rm kin}$")
    if fit is not None:
        rate, t0, t1, logamp = fit
        span = np.linspace(t0, t1, 50)
        ax.semilogy(span, np.exp(logamp + rate * span), "k--", lw=1.2,
                    label=f"fit: growth rate {rate:.3g} per T")
    ax.set_ylabel(r"$E_{\rm mag} / E_{\rm kin}$")
    ax.legend(fontsize=8)


def mach_panel(ax, data, tau, fit):
    ax.plot(tau, data["mach_rms"], lw=1.3)
    ax.set_ylabel("rms Mach number")


def divb_panel(ax, data, tau, fit):
    for name, style in (("divb_error_mean", "-"), ("divb_error_max", "--")):
        if has_column(data, name) and (data[name] > 0).any():
            ok = data[name] > 0
            ax.semilogy(tau[ok], data[name][ok], ls=style, lw=1.2, label=name.split("_")[-1])
    ax.set_ylabel(r"$h|\nabla\cdot B|/|B|$")
    ax.legend(fontsize=8)


def alpha_panel(ax, data, tau, fit):
    for name, style in (("alpha_b_mean", "-"), ("alpha_b_max", "--")):
        if has_column(data, name):
            ax.plot(tau, data[name], ls=style, lw=1.2, label=name.split("_")[-1])
    ax.set_ylabel(r"resistivity switch $\alpha_B$")
    ax.legend(fontsize=8)


def log_density_sample(snap):
    """s = ln(rho / rho0) and volume weights m / rho of one snapshot."""
    rho0 = snap["Masses"].sum() / np.prod(snap["BoxSize"])
    return np.log(snap["Densities"] / rho0), snap["Masses"] / snap["Densities"]


def density_pdf_stats(folder, turnover):
    """Weighted mean and standard deviation of s over the snapshots with
    t >= 2T (or the last one), the mean rms Mach over the same window, and the
    implied b from sigma_s^2 = ln(1 + b^2 M^2)."""
    snaps = snapshot_times(folder)
    window = [s for s in snaps if s[0] >= 2 * turnover * (1 - 1e-9)] or snaps[-1:]
    s_all, w_all = zip(*(log_density_sample(read_snapshot(p)) for _, p in window))
    s, w = np.concatenate(s_all), np.concatenate(w_all)
    mean_s = float(np.average(s, weights=w))
    sigma_s = float(np.sqrt(np.average((s - mean_s) ** 2, weights=w)))
    data = read_energy(folder)
    mach = None
    if has_column(data, "mach_rms"):
        late = data["time"] >= 2 * turnover * (1 - 1e-9)
        mach = float(np.mean(data["mach_rms"][late] if late.any() else data["mach_rms"][-1:]))
    b = float(np.sqrt(np.expm1(sigma_s**2)) / mach) if mach else None
    # SPH volumes m/rho need not tile the box: with strong contrasts the kernel
    # smooths sheet mass into the voids beside them, so sum m/rho < V (0.73 V
    # at 16^3, 2 T) and <s>_V sits above -sigma^2/2. sigma_s is the same in
    # the mass and volume weightings of a log-normal, so it is the robust number.
    volume = float(np.prod(read_snapshot(window[-1][1])["BoxSize"]))
    stats = {"sigma_s": sigma_s, "mean_s": mean_s, "mach_rms": mach, "b": b,
             "sph_volume_over_box": float(w.sum()) / (len(window) * volume),
             "snapshots": [os.path.basename(p) for _, p in window]}
    return stats, s, w, window


def plot_density_pdf(folder, title, turnover):
    snaps = snapshot_times(folder)
    if not snaps:
        print(f"plot_turbulence: no snapshots in {folder}; skipping the density PDF",
              file=sys.stderr)
        return None
    stats, s, w, window = density_pdf_stats(folder, turnover)
    mu, sigma = stats["mean_s"], stats["sigma_s"]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    pdf, edges = np.histogram(s, bins=80, weights=w, density=True)
    centres = 0.5 * (edges[1:] + edges[:-1])
    ax.semilogy(centres[pdf > 0], pdf[pdf > 0], drawstyle="steps-mid", lw=1.3,
                label=f"SPH particles, {len(window)} snapshot(s)")
    fine = np.linspace(edges[0], edges[-1], 400)
    gauss = np.exp(-0.5 * ((fine - mu) / sigma) ** 2) / (sigma * np.sqrt(2 * np.pi))
    ax.semilogy(fine, gauss, "k--", lw=1.1,
                label="log-normal: weighted mean and variance of s")
    ax.set_ylim(max(pdf[pdf > 0].min() * 0.5, 1e-5), pdf.max() * 3)
    ax.set_xlabel(r"$s = \ln(\rho / \rho_0)$")
    ax.set_ylabel(r"volume-weighted PDF $p_V(s)$")
    lines = [rf"$\sigma_s$ = {sigma:.3f}, $\langle s\rangle$ = {mu:.3f}",
             rf"$\sum m/\rho$ = {stats['sph_volume_over_box']:.2f} V"]
    if stats["b"] is not None:
        lines.append(rf"$\mathcal{{M}}_{{\rm rms}}$ = {stats['mach_rms']:.2f}, "
                     rf"$b$ = {stats['b']:.3f}")
    # the numbers go in the legend, which matplotlib places clear of the curves
    ax.legend(fontsize=8, title="\n".join(lines), title_fontsize=9, loc="best")
    ax.grid(alpha=0.3, which="both")
    t_first = window[0][0] / turnover
    ax.set_title(f"{title}: density PDF, t/T >= {t_first:.2f}" if len(window) > 1
                 else f"{title}: density PDF, t/T = {t_first:.2f}", fontsize=10)
    fig.tight_layout()
    save_atomically(fig, os.path.join(folder, "density_pdf.png"), dpi=100)
    write_json_atomically(stats, os.path.join(folder, "density_pdf.json"))
    mach = "n/a" if stats["mach_rms"] is None else f"{stats['mach_rms']:.4g}"
    b = "n/a" if stats["b"] is None else f"{stats['b']:.4g}"
    print(f"plot_turbulence: density PDF over {len(window)} snapshot(s): "
          f"sigma_s = {sigma:.4g}, mean_s = {mu:.4g}, mach_rms = {mach}, b = {b} "
          "(Gaussian fit by the volume-weighted mean and variance of s)")
    return stats


def plot_compare(folders, labels, time, output, turnover, pixels, title):
    maps = []
    for k, folder in enumerate(folders):
        snaps = snapshot_times(folder)
        if not snaps:
            sys.exit(f"plot_turbulence: no snapshots in {folder}")
        t, path = min(snaps, key=lambda s: abs(s[0] - time))
        if abs(t - time) > 1e-6 * max(1.0, abs(time)):
            print(f"plot_turbulence: {folder}: no snapshot at t = {time:g}; "
                  f"using the nearest, t = {t:g}", file=sys.stderr)
        snap = read_snapshot(path)
        if "MagneticFluxDensities" not in snap:
            sys.exit(f"plot_turbulence: {path} has no MagneticFluxDensities")
        label = labels[k] if k < len(labels) else os.path.basename(folder.rstrip("/"))
        when = f"t/T = {t / turnover:.2f}" if turnover else f"t = {t:.3g}"
        maps.append((project(snap, "Bx", pixels=pixels), map_extent(snap), f"{label}, {when}"))
    # one symmetric scale, so that the runs' fields compare by colour
    limit = max(np.abs(image).max() for image, _, _ in maps)
    fig, axes = plt.subplots(1, len(maps), figsize=(4.2 * len(maps) + 1.2, 4.6), squeeze=False,
                             sharey=True, layout="constrained")
    for k, (ax, (image, extent, label)) in enumerate(zip(axes[0], maps)):
        im = show_column_bx(fig, ax, image, extent, label, limit=limit, colorbar=False)
        if k:
            ax.set_ylabel("")
    fig.colorbar(im, ax=list(axes[0]), shrink=0.85, label=r"$\int B_x\,dz$")
    fig.suptitle(title or r"column $B_x$ (projection along z)")
    os.makedirs(os.path.dirname(os.path.abspath(output)), exist_ok=True)
    save_atomically(fig, output, dpi=100, bbox_inches="tight")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", help="run folder: maps, growth and density PDF")
    ap.add_argument("--title", default=None)
    ap.add_argument("--turnover", type=float, help="turnover time T; times shown as t/T")
    ap.add_argument("--fit", type=float, nargs=4, metavar=("RATE", "T0", "T1", "LOGAMP"),
                    help="ln(E_mag/E_kin) = LOGAMP + RATE t/T for T0 <= t/T <= T1")
    ap.add_argument("--pixels", type=int, default=256)
    ap.add_argument("--compare", nargs="+", metavar="DIR", help="runs for side-by-side B_x maps")
    ap.add_argument("--labels", nargs="*", default=[], help="one label per --compare run")
    ap.add_argument("--time", type=float, help="--compare: snapshot time (code units)")
    ap.add_argument("--output", help="--compare: the PNG to write")
    a = ap.parse_args()
    if a.turnover is not None and not a.turnover > 0:
        ap.error("--turnover must be positive")
    if a.pixels < 1:
        ap.error("--pixels must be positive")
    if a.compare:
        if a.time is None or not a.output:
            ap.error("--compare needs --time and --output")
        plot_compare(a.compare, a.labels, a.time, a.output, a.turnover, a.pixels, a.title)
    if a.dir:
        if a.turnover is None:
            ap.error("--dir needs --turnover")
        if not os.path.isdir(a.dir):
            sys.exit(f"plot_turbulence: no folder {a.dir}")
        title = a.title or "Driven turbulence"
        plot_maps(a.dir, title, a.turnover, a.pixels)
        plot_growth(a.dir, title, a.turnover, a.fit)
        plot_density_pdf(a.dir, title, a.turnover)
    if not a.dir and not a.compare:
        ap.error("give --dir or --compare")


if __name__ == "__main__":
    main()
