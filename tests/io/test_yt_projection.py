#!/usr/bin/python3
"""A yt projection of a uniform periodic lattice is flat, so yt reads our
smoothing lengths as the kernel's support radius; and a SWIFT-style reader
(swiftsimio: SmoothingLengths times HydroScheme's 'Kernel gamma') recovers the
same support radius and the lattice's density.

    /usr/bin/python3 tests/io/test_yt_projection.py SNAPSHOT.hdf5 WORKDIR

SNAPSHOT is make_test_snapshot's lattice (N = side^3, unit box, rho = 1,
cubic spline with engine h = 1.2 dx). Also checks that the old layout
(SmoothingLength = the engine's h = H / 2, a hard link to SmoothingLengths)
renders as a checkerboard, so that this test can tell the two apart.
Exits 0 on success, 1 on failure, 77 (ctest's skip code) without yt.
"""
import os
import shutil
import sys

FLATNESS = 0.01  # max/min - 1 of the projected column density


def fail(message):
    print(f"test_yt_projection: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    path, work = sys.argv[1], sys.argv[2]
    try:
        import h5py
        import numpy as np
        import yt
    except ImportError as e:
        print(f"test_yt_projection: SKIP: cannot import yt or h5py ({e})", file=sys.stderr)
        sys.exit(77)
    yt.set_log_level(40)

    def column_density(snapshot, pixels=64):
        """yt's SPH projection along z, in code units (rho L_z = 1 expected)."""
        ds = yt.load(snapshot)
        plot = yt.ProjectionPlot(ds, "z", ("gas", "density"), buff_size=(pixels, pixels))
        return np.asarray(plot.frb[("gas", "density")].to("code_mass/code_length**2").d)

    def flatness(image):
        # The box is periodic, so no edge needs cropping; a margin is kept
        # anyway so that the check does not depend on yt's edge handling.
        k = image.shape[0] // 10
        inner = image[k:-k, k:-k]
        return inner.max() / inner.min() - 1

    # 1. yt: SmoothingLength is the support radius H.
    image = column_density(path)
    flat = flatness(image)
    print(f"test_yt_projection: yt projection: mean {image.mean():.6f}, "
          f"max/min - 1 = {flat:.3e} (limit {FLATNESS})")
    if not flat < FLATNESS:
        fail(f"projected density of a uniform lattice is not flat: max/min - 1 = {flat:.3e}")
    if abs(image.mean() - 1) > FLATNESS:
        fail(f"projected density of a uniform unit box has mean {image.mean()}, expected 1")

    # 2. A SWIFT-style reader: H = Kernel gamma x SmoothingLengths, and the SPH
    #    density (cubic spline of support H) at a lattice site is rho = 1.
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        h_swift = g["SmoothingLengths"][:]
        support = g["SmoothingLength"][:]
        gamma = float(np.atleast_1d(f["HydroScheme"].attrs["Kernel gamma"])[0])
        x = g["Coordinates"][:]
        m = g["Masses"][:]
        box = np.asarray(f["Header"].attrs["BoxSize"], dtype=float)
    if abs(gamma - 1.825742) > 1e-6:
        fail(f"HydroScheme 'Kernel gamma' is {gamma}, expected the 3D cubic spline's 1.825742")
    if not np.allclose(support, gamma * h_swift, rtol=1e-14):
        fail("SmoothingLength is not Kernel gamma x SmoothingLengths")
    d = x - x[0]
    d -= box * np.round(d / box)
    q = np.sqrt((d * d).sum(axis=1)) / support
    w = np.where(q < 0.5, 1 - 6 * q**2 + 6 * q**3, 2 * np.clip(1 - q, 0, None) ** 3)
    rho = float((m * 8 / (np.pi * support**3) * w).sum())
    print(f"test_yt_projection: SWIFT-style density at a lattice site: {rho:.6f}")
    if abs(rho - 1) > FLATNESS:
        fail(f"SPH density with support Kernel gamma x SmoothingLengths is {rho}, expected 1")

    # 3. The old layout, SmoothingLength = the engine's h = H / 2, must fail
    #    the flatness check (a checkerboard), or this test proves nothing.
    os.makedirs(work, exist_ok=True)
    legacy = os.path.join(work, "legacy_smoothing_length.hdf5")
    shutil.copy(path, legacy)
    with h5py.File(legacy, "r+") as f:
        g = f["PartType0"]
        del g["SmoothingLength"]
        g["SmoothingLength"] = support / 2
    old = flatness(column_density(legacy))
    print(f"test_yt_projection: old convention (h = H/2): max/min - 1 = {old:.3e}")
    if not old > FLATNESS:
        fail(f"the old smoothing-length convention also looks flat ({old:.3e}); "
             "the check cannot tell them apart")
    print("test_yt_projection: OK")


if __name__ == "__main__":
    main()
