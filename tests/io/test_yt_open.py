#!/usr/bin/python3
"""Checks that yt's SWIFT frontend opens one of our snapshots.

    /usr/bin/python3 tests/io/test_yt_open.py SNAPSHOT.hdf5 EXPECTED_N BOXSIZE

Exits 0 on success, 1 with a message on failure, and 77 (ctest's skip code)
when yt itself cannot be imported.
"""
import sys


def fail(message):
    print(f"test_yt_open: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def step(description, action):
    """Runs one yt call; any exception becomes a failure naming the step."""
    try:
        return action()
    except Exception as e:  # yt raises many types (KeyError, YTFieldNotFound, ...)
        fail(f"{description} raised {type(e).__name__}: {e}")


def main():
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    path, expected_n = sys.argv[1], int(sys.argv[2])
    # BOXSIZE: one length for a cube, or Lx,Ly,Lz.
    box = [float(b) for b in sys.argv[3].split(",")]
    box = box * 3 if len(box) == 1 else box

    try:
        import numpy as np
        import yt
    except ImportError as e:
        print(f"test_yt_open: SKIP: cannot import yt ({e})", file=sys.stderr)
        sys.exit(77)
    yt.set_log_level(40)  # errors only; the info lines are noise here

    ds = step(f"yt.load({path!r})", lambda: yt.load(path))
    if type(ds).__name__ != "SwiftDataset":
        fail(f"yt opened {path} as {type(ds).__name__}, not SwiftDataset")

    width = ds.domain_width.to("code_length").d
    if not np.allclose(width, box, rtol=1e-12):
        fail(f"domain_width is {width}, expected {box}")

    # yt builds its particle index (which reads SmoothingLength) lazily here.
    ad = step("building the particle index (ds.all_data())", ds.all_data)
    for field in [("gas", "density"), ("PartType0", "Density")]:
        rho = step(f"reading {field}", lambda: ad[field].d)
        if rho.size != expected_n:
            fail(f"{field} has {rho.size} entries, expected {expected_n}")
        if not (np.all(np.isfinite(rho)) and np.all(rho > 0)):
            fail(f"{field} has non-finite or non-positive entries")

    # An SPH-interpolated slice exercises smoothing lengths and periodicity.
    def sph_slice():
        frb = ds.slice(2, 0.5 * box[2]).to_frb(ds.domain_width[0], 16, height=ds.domain_width[1])
        return frb[("gas", "density")].d

    image = step("an SPH slice of ('gas', 'density')", sph_slice)
    if not (np.all(np.isfinite(image)) and np.all(image > 0)):
        fail("SPH slice of ('gas', 'density') has non-finite or empty pixels")

    print(f"test_yt_open: OK: {path}: {expected_n} particles, box {width}, "
          f"mean density {rho.mean():.6g}, slice density {image.min():.4g}..{image.max():.4g}")


if __name__ == "__main__":
    main()
