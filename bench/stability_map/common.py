"""What every axis shares: the bounds, running an app once per cell (reusing a
run whose command and binary are unchanged), reading its energy.csv, and
painting a grid of verdicts."""

import concurrent.futures
import csv
import json
import os
import shlex
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

# A pair within a tenth of the local spacing has collapsed: the tensile and
# pairing instabilities bring pairs to 1e-4 to 0.05 of it, while a shock front's
# close approaches stay at 0.16-0.33 (measured on every map below; the shock
# map's first floor, 1/3, was set before those runs and caught the latter).
CLUMPED_BELOW = 0.1


BOUNDS = {"energy_drift": 1e-2, "divb_error_weighted_max": 0.1, "min_separation": CLUMPED_BELOW,
          "plateau_error": 0.05, "overshoot": 0.25, "l1_density": 0.1}


VISCOSITY = ["const", "mm97", "cd10", "tp"]


RESISTIVITY = ["const", "pm05", "tp13"]


def run_cached(app, folder, flags, snapshots=False):
    """Runs app with flags into folder (one thread, no snapshots unless asked),
    unless a summary from the same command and binary is there; its summary, or
    a stand-in naming what went wrong."""
    cmd = [app] + shlex.split(flags) + ["--out", folder, "--quiet", "--no-plot", "--overwrite",
                                        "--threads", "1"] + ([] if snapshots else ["--no-snapshots"])
    st = os.stat(app)
    key = " ".join(cmd) + f"\n{st.st_size} {st.st_mtime_ns}"
    stamp, summary = os.path.join(folder, "map_command.txt"), os.path.join(folder, "summary.json")
    if not (os.path.exists(summary) and os.path.exists(stamp) and open(stamp).read() == key):
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if not os.path.exists(summary):
            return {"status": "no summary", "error": proc.stdout[-500:]}
        with open(stamp, "w") as f:
            f.write(key)
    return json.load(open(summary))


VERDICT_COLOURS = ListedColormap(["#4caf50", "#ffb300", "#e53935"])  # green, amber, red


def paint_cells(ax, grid, colour_of, text_of, fontsize):
    """Each cell of grid (rows of run records, None where none ran) coloured by
    colour_of(record) (0 green, 1 amber, 2 red; red where none) and labelled."""
    ax.imshow([[colour_of(c) if c else 2 for c in row] for row in grid], cmap=VERDICT_COLOURS,
              vmin=0, vmax=2, aspect="auto")
    for i, row in enumerate(grid):
        for j, c in enumerate(row):
            if c:
                ax.text(j, i, text_of(c), ha="center", va="center", fontsize=fontsize)


def verdict_grid(rows, row_keys, row_of, col_keys, col_of):
    """rows laid out for paint_cells: row_keys by col_keys, each record at
    (row_of(record), col_of(record)), None where no run landed."""
    grid = [[None] * len(col_keys) for _ in row_keys]
    for r in rows:
        grid[row_keys.index(row_of(r))][col_keys.index(col_of(r))] = r
    return grid


def save_figure(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def read_series(folder, columns):
    """{column: [(time, value), ...]} from folder/energy.csv; empty where absent."""
    path = os.path.join(folder, "energy.csv")
    if not os.path.exists(path):
        return {c: [] for c in columns}
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {c: [(float(r["time"]), float(r[c])) for r in rows if r.get(c) not in (None, "")]
            for c in columns}


def rows_above(series, level):
    """How many rows (synchronised times, each at least one step apart) had a
    value above level."""
    return sum(v > level for _, v in series)


def growth(series):
    """How much a non-negative error grew over the run's second half: its last
    value over its value at half time (inf where it started from zero)."""
    if len(series) < 3:
        return float("nan")
    t_end = series[-1][0]
    half = min(series, key=lambda tv: abs(tv[0] - 0.5 * t_end))[1]
    return series[-1][1] / half if half > 0 else float("inf")


def energy_error_series(total):
    if not total:
        return []
    e0 = total[0][1]
    return [(t, abs(v - e0) / abs(e0)) for t, v in total]


def first_words(error):
    """The engine's stop message, without the particle list: 'non-finite
    sound_speed in stage density at step 0'."""
    cut = error.split(" (t =")[0]
    return cut.replace("'", "")[:60]


def run_axis(a, label, todo, runner, record):
    """Runs todo (a.jobs at once, one thread each), turns each result into a
    CSV row with record(case, *result) -> (row, progress text), and prints the
    progress; the rows in the order of todo."""
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for k, result in enumerate(pool.map(lambda c: runner(a.bin, a.out, c), todo)):
            row, text = record(*result)
            rows.append(row)
            print(f"[{label} {k + 1}/{len(todo)}] {text}", flush=True)
    return rows


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
