"""Pictures of a cell either side of each edge: the particles around the
closest pair, rerun with snapshots, and the decades axis as errors per decade."""

import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from stability_map.common import run_cached  # noqa: E402
from stability_map.decades import LOST_ABOVE  # noqa: E402
from stability_map.field import OT_N, OT_STANDARD_BETA, ot_t_end  # noqa: E402


# (name, title, [(caption, app, flags, periodic axes)]): the left cell holds, the
# right one does not; each is rerun with ten snapshots, and the picture shows
# the particles around the closest pair of the snapshot where it is closest.
PICTURES = [
    ("shock", "shock slab: a close approach at the front (MHD, tp13, beta 1)",
     [("Mach 2: stable", "sph-shock-tube",
       "--dim 2 --n 100 --perturbation 0.05 --mach 2 --mhd --plasma-beta 1", (False, True)),
      ("Mach 10: closest pair < 1/3", "sph-shock-tube",
       "--dim 2 --n 100 --perturbation 0.05 --mach 10 --mhd --plasma-beta 1", (False, True))]),
    ("pairing", "pairing: the cubic spline either side of its edge",
     [("hfact 1.1 (N 45): stable", "sph-pairing", "--kernel cubic --hfact 1.1", (True,) * 3),
      ("hfact 1.2 (N 58): paired", "sph-pairing", "--kernel cubic --hfact 1.2", (True,) * 3)]),
    ("blast", "MHD blast without the Borve correction",
     [("beta 1: stable", "sph-mhd-blast", "--plasma-beta 1 --no-tensile-correction",
       (True, True)),
      ("beta 2e-4: clumped", "sph-mhd-blast", "--plasma-beta 2e-4 --no-tensile-correction",
       (True, True))]),
    ("ot", "Orszag-Tang without the Borve correction",
     [("beta 10/3 (standard): amber, pairs within 0.5", "sph-orszag-tang",
       f"--n {OT_N} --t-end {ot_t_end(OT_STANDARD_BETA):.6g} --no-tensile-correction",
       (True, True)),
      ("beta 0.01: clumped", "sph-orszag-tang",
       f"--n {OT_N} --plasma-beta 0.01 --t-end {ot_t_end(0.01):.6g} --no-tensile-correction",
       (True, True))]),
    ("viscosity", "hydro shock slab at Mach 10, C = 0.1: the viscosity switch",
     [("const: stable", "sph-shock-tube",
       "--dim 2 --n 100 --perturbation 0.05 --mach 10 --courant 0.1 --force-factor 0.1",
       (False, True)),
      ("mm97: particles pass through the front", "sph-shock-tube",
       "--dim 2 --n 100 --perturbation 0.05 --mach 10 --courant 0.1 --force-factor 0.1 "
       "--viscosity-switch mm97", (False, True))]),
]


def nearest_ratios(snapshot, periodic):
    """(positions, each particle's nearest-neighbour distance over its local
    spacing (m / rho)^(1/d), the index of its nearest neighbour)."""
    import h5py
    import numpy as np
    with h5py.File(snapshot, "r") as f:
        dim = int(f["Header"].attrs["Dimension"][0])
        box = np.asarray(f["Header"].attrs["BoxSize"], dtype=float)[:dim]
        x = np.asarray(f["PartType0/Coordinates"], dtype=float)[:, :dim]
        spacing = (np.asarray(f["PartType0/Masses"]) /
                   np.asarray(f["PartType0/Densities"])) ** (1.0 / dim)
    wrap = np.array([box[k] if k < len(periodic) and periodic[k] else 0.0 for k in range(dim)])
    nearest = np.empty(len(x))
    partner = np.empty(len(x), dtype=int)
    for lo in range(0, len(x), 512):
        d = x[lo:lo + 512, None, :] - x[None, :, :]
        d -= wrap * np.round(d / np.where(wrap > 0, wrap, 1.0))
        r = np.sqrt((d * d).sum(axis=2))
        r[np.arange(len(r)), np.arange(lo, lo + len(r))] = np.inf
        partner[lo:lo + 512] = r.argmin(axis=1)
        nearest[lo:lo + 512] = r.min(axis=1)
    return x, nearest / spacing, partner, wrap, spacing


def closest_snapshot(folder, periodic):
    """The snapshot whose closest pair (over the local spacing) is the closest."""
    best = None
    for name in sorted(os.listdir(folder)):
        if name.startswith("snapshot_") and name.endswith(".hdf5"):
            x, ratio, partner, wrap, spacing = nearest_ratios(os.path.join(folder, name), periodic)
            if best is None or ratio.min() < best[1].min():
                best = (x, ratio, partner, wrap, spacing, name)
    return best


def draw_pictures(a, report, smoke):
    """Runs the PICTURES cells with snapshots and draws each pair side by side:
    the particles within 4 spacings of the closest pair (in 3D a slab one
    spacing thick), coloured by their nearest-neighbour ratio."""
    import numpy as np
    done = []
    for slug, title, cells in PICTURES[2:3] if smoke else PICTURES:
        fig, axes = plt.subplots(1, 2, figsize=(8.6, 3.9))
        sc = None
        for side, ax, (caption, app, flags, periodic) in zip(("holds", "breaks"), axes, cells):
            folder = os.path.join(a.out, "pictures", f"{slug}-{side}")
            summary = run_cached(os.path.join(a.bin, app), folder, flags + " --max-snapshots 20",
                                 snapshots=True)
            found = closest_snapshot(folder, periodic) if summary.get("status") == "ok" else None
            if found is None:
                ax.set_title(f"{caption}\n(no snapshot)", fontsize=7)
                continue
            x, ratio, partner, wrap, spacing, name = found
            i = int(ratio.argmin())
            d = x - x[i]
            d -= wrap * np.round(d / np.where(wrap > 0, wrap, 1.0))
            window = 4 * spacing[i]
            near = np.all(np.abs(d[:, :2]) < window, axis=1)
            if x.shape[1] == 3:
                near &= np.abs(d[:, 2]) < spacing[i]
            sc = ax.scatter(d[near, 0] / spacing[i], d[near, 1] / spacing[i], c=ratio[near],
                            cmap="viridis_r", vmin=0, vmax=1, s=14)
            j = partner[i]
            ax.scatter([0, d[j, 0] / spacing[i]], [0, d[j, 1] / spacing[i]], facecolors="none",
                       edgecolors="red", s=80, linewidths=1.2)
            ax.set_aspect("equal")
            ax.set_xlim(-4, 4)
            ax.set_ylim(-4, 4)
            ax.set_title(f"{caption}\nsnapshot {name[9:13]}: closest pair {ratio[i]:.2g}, "
                         f"{100 * np.mean(ratio < 0.5):.1f} % within 0.5", fontsize=6.5)
            ax.set_xlabel("x / local spacing, from the closest pair", fontsize=7)
            ax.tick_params(labelsize=6)
        if sc is not None:
            fig.colorbar(sc, ax=axes, shrink=0.8, label="nearest neighbour / local spacing")
        fig.suptitle(title, fontsize=8)
        path = os.path.join(report, f"stability_map_picture_{slug}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        done.append((title, os.path.basename(path)))
        print(f"[pictures] {title}: {path}", flush=True)
    return done


def draw_decade_picture(a, report):
    """The decades axis' edge as a picture: each decade's median and largest
    relative error for tp13 at 10 decades, without cleaning (holds) and with
    it (a decade lost), from the map's own runs."""
    cells = []
    for tag, label in ((0, "no cleaning: scale free"), (1, "cleaning (c_h = v_fast): lost")):
        path = os.path.join(a.out, "runs", f"decades-tp13-clean{tag}-d10", "summary.json")
        if not os.path.exists(path):
            return None
        cells.append((label, json.load(open(path)).get("diagnostics", {}).get("decades", [])))
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for (label, table), colour in zip(cells, ("#2e7d32", "#c62828")):
        ks = [row["decade"] for row in table]
        ax.semilogy(ks, [row["median"] for row in table], "o-", color=colour,
                    label=label + " (median)")
        ax.semilogy(ks, [row["max"] for row in table], "x--", color=colour, alpha=0.6,
                    label=label + " (max)")
    ax.axhline(LOST_ABOVE, color="k", lw=0.8, ls=":")
    ax.set_xlabel("decade k: |B| between 10^-(k+1) and 10^-k of its peak")
    ax.set_ylabel("relative error |B_y - b| / b")
    ax.set_title("field decades, tp13, 10 decades: either side of the edge", fontsize=8)
    ax.legend(fontsize=6)
    fig.tight_layout()
    path = os.path.join(report, "stability_map_picture_decades.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return ("field decades: cleaning carries an absolute div B error into the weak decades",
            os.path.basename(path))


def pictures_axis(a, level, report):
    done = draw_pictures(a, report, level == "smoke")
    decades = draw_decade_picture(a, report)
    if decades:
        done.append(decades)
    lines = ["## Either side of each edge", "",
             "Each picture shows one cell that holds (left) and one that does not (right), "
             "rerun with snapshots: the particles within 4 local spacings of the closest pair "
             "(circled red) of the snapshot where that pair is closest, coloured by each "
             "particle's nearest neighbour over its local spacing (in 3D a slab one spacing "
             "thick).", ""]
    for title, png in done:
        lines += [f"![{title}]({png})", ""]
    return [], lines
