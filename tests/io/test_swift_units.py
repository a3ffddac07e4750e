#!/usr/bin/env python3
"""Snapshots carry SWIFT's unit metadata, as swiftsimio reads it (issue 28).

Checked with h5py against the names SWIFT writes (src/common_io.c and
src/units.c of SWIFT; swiftsimio's metadata reader):
- the Units group holds exactly SWIFT's five base units, each a float64 of
  shape (1,) (swiftsimio refuses any other attribute there);
- every PartType0 dataset has the five exponents "U_M exponent" ... "U_T
  exponent" (float32, shape (1,)), the a- and h-scale exponents, the two
  conversion factors, the cgs expression and a description; the exponents of
  the datasets with a known dimension are the physical ones (B in the units
  where the magnetic pressure is B^2/2: M^1/2 L^-1/2 t^-1);
- ParticleIDs are uint64, vectors N x 3 in every dimension;
- the Header attributes swiftsimio uses are there and of its shapes.
If swiftsimio can be imported (SWIFTSIMIO_PATH or installed), it also loads
each snapshot and checks a field's units.

    test_swift_units.py SPH_SOD SPH_ORSZAG_TANG WORK
"""
import os
import shutil
import subprocess
import sys

try:
    import h5py
    import numpy as np
except ImportError:
    print("h5py or numpy is not installed: skipped")
    sys.exit(77)

sod, orszag_tang, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def fail(message):
    failures.append(message)
    print("FAIL:", message)


runs = {
    "sod-1d": [sod, "--n", "104", "--t-end", "0.01", "--dt-out", "0.01"],
    "orszag-tang-2d": [orszag_tang, "--n", "16", "--t-end", "0.01", "--dt-out", "0.01"],
}
# (M, L, t) per dataset; I and T are 0 everywhere.
expected = {
    "Coordinates": (0, 1, 0),
    "Velocities": (0, 1, -1),
    "Masses": (1, 0, 0),
    "Densities": (1, -3, 0),
    "Density": (1, -3, 0),  # yt's name: a hard link to Densities
    "InternalEnergies": (0, 2, -2),
    "InternalEnergy": (0, 2, -2),
    "SmoothingLengths": (0, 1, 0),
    "SmoothingLength": (0, 1, 0),
    "Pressures": (1, -1, -2),
    "ParticleIDs": (0, 0, 0),
    "ViscosityParameters": (0, 0, 0),
    "ConductivityParameters": (0, 0, 0),
    "MagneticFluxDensities": (0.5, -0.5, -1),
    "MagneticDivergences": (0.5, -1.5, -1),
    "DednerScalarsOverCleaningSpeeds": (0.5, -0.5, -1),
    "ResistivityParameters": (0, 0, 0),
}
base_units = ["Unit mass in cgs (U_M)", "Unit length in cgs (U_L)", "Unit time in cgs (U_t)",
              "Unit current in cgs (U_I)", "Unit temperature in cgs (U_T)"]
exponent_names = ["U_M exponent", "U_L exponent", "U_t exponent", "U_I exponent", "U_T exponent",
                  "a-scale exponent", "h-scale exponent"]
text_names = ["Expression for physical CGS units", "Lossy compression filter", "Description"]
factor_names = ["Conversion factor to CGS (not including cosmological corrections)",
                "Conversion factor to physical CGS (including cosmological corrections)"]

snapshots = []
for name, command in runs.items():
    out = os.path.join(work, name)
    r = subprocess.run(command + ["--no-plot", "--quiet", "--out", out], capture_output=True,
                       text=True)
    if r.returncode != 0:
        fail(f"{name}: the run failed: {r.stderr[-300:]}")
        continue
    path = os.path.join(out, "snapshot_0001.hdf5")
    snapshots.append(path)
    with h5py.File(path, "r") as f:
        units = f["Units"].attrs
        if sorted(units.keys()) != sorted(base_units):
            fail(f"{name}: Units holds {sorted(units.keys())}, not SWIFT's five base units")
        for key in base_units:
            value = units.get(key)
            if value is None or value.shape != (1,) or value.dtype != np.float64:
                fail(f"{name}: Units/{key} is {value!r}, not a float64 of shape (1,)")
        header = f["Header"].attrs
        n = f["PartType0/Coordinates"].shape[0]
        for key, shape in (("BoxSize", (3,)), ("NumPart_ThisFile", (7,)), ("NumPart_Total", (7,)),
                           ("Time", (1,)), ("Dimension", (1,)), ("Scale-factor", (1,)),
                           ("Redshift", (1,)), ("CanHaveTypes", (7,))):
            if key not in header or header[key].shape != shape:
                fail(f"{name}: Header/{key} missing or not of shape {shape}")
        if header["NumPart_ThisFile"][0] != n:
            fail(f"{name}: NumPart_ThisFile[0] = {header['NumPart_ThisFile'][0]}, not {n}")
        if header.get("OutputType") != b"FullVolume":
            fail(f"{name}: Header/OutputType is {header.get('OutputType')!r}")
        if f["Cosmology"].attrs["Cosmological run"][0] != 0:
            fail(f"{name}: Cosmology/Cosmological run is not 0")
        gas = f["PartType0"]
        for dataset in gas:
            d = gas[dataset]
            attrs = d.attrs
            for key in exponent_names + factor_names:
                value = attrs.get(key)
                if value is None or value.shape != (1,):
                    fail(f"{name}: {dataset} lacks '{key}' as a one-element array")
            for key in exponent_names:
                if key in attrs and attrs[key].dtype != np.float32:
                    fail(f"{name}: {dataset}/{key} is {attrs[key].dtype}, not float32")
            for key in text_names:
                if not isinstance(attrs.get(key), bytes):
                    fail(f"{name}: {dataset} lacks the text attribute '{key}'")
            if dataset not in expected:  # every dataset's dimensions are checked
                fail(f"{name}: {dataset} has no expected dimensions in this test")
            elif all(k in attrs for k in exponent_names[:5]):
                got = tuple(float(attrs[k][0]) for k in exponent_names[:5])
                want = expected[dataset] + (0, 0)
                if got != want:
                    fail(f"{name}: {dataset} has exponents (M, L, t, I, T) = {got}, not {want}")
            if d.ndim == 2 and d.shape[1] != 3:
                fail(f"{name}: {dataset} is N x {d.shape[1]}, not N x 3")
        for vector in ("Coordinates", "Velocities"):
            if gas[vector].shape != (n, 3):
                fail(f"{name}: {vector} has shape {gas[vector].shape}, not ({n}, 3)")
        if gas["ParticleIDs"].dtype != np.uint64:
            fail(f"{name}: ParticleIDs are {gas['ParticleIDs'].dtype}, not uint64")
        expression = gas["Velocities"].attrs["Expression for physical CGS units"]
        if expression != b"U_L U_t^-1  [ cm s^-1 ]":
            fail(f"{name}: Velocities' cgs expression is {expression!r}")
        if "MagneticFluxDensities" not in gas and name.startswith("orszag"):
            fail(f"{name}: no MagneticFluxDensities")

# swiftsimio itself, where it can be imported (it is not a Debian package).
if os.environ.get("SWIFTSIMIO_PATH"):
    sys.path.insert(0, os.environ["SWIFTSIMIO_PATH"])
try:
    import warnings
    warnings.simplefilter("ignore")
    import swiftsimio
except Exception:
    swiftsimio = None
    print("note: swiftsimio is not importable here: the h5py checks stand alone")
if swiftsimio is not None:
    for path in snapshots:
        data = swiftsimio.load(path)
        velocity = data.gas.velocities
        if str(velocity.units) not in ("cm/s", "cm*s**(-1)"):
            fail(f"swiftsimio reads {path}'s velocities in {velocity.units}, not cm/s")
        if str(data.gas.densities.units) not in ("g/cm**3", "g*cm**(-3)"):
            fail(f"swiftsimio reads {path}'s densities in {data.gas.densities.units}")
        print(f"swiftsimio {swiftsimio.__version__}: {path}: velocities in {velocity.units}, "
              f"densities in {data.gas.densities.units}")

if failures:
    print(f"test_swift_units: {len(failures)} failures")
    sys.exit(1)
print(f"test_swift_units: all checks passed ({len(snapshots)} snapshots)")
