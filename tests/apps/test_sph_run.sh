#!/usr/bin/env bash
# sph-run as a user runs it: every kind of bad initial-conditions file is
# refused before anything runs (exit 2, a message naming the file, the dataset
# and the first bad index); other apps' snapshots run; and sph-run on
# sph-sod's own t = 0 snapshot reproduces sph-sod.
#
#   test_sph_run.sh sph-run sph-sod sph-orszag-tang WORK
set -u
run="$1"; sod="$2"; ot="$3"; work="$4"
py=/usr/bin/python3
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# The reference runs. Output times cut steps, so both runs use the same ones.
sod_flags=(--t-end 0.02 --dt-out 0.02 --no-plot --quiet --threads 2 --timesteps global)
"$sod" --n 200 "${sod_flags[@]}" --out "$work/sod" > "$work/sod.log" 2>&1 \
  || fail "sph-sod failed: $(cat "$work/sod.log")"
good="$work/sod/snapshot_0000.hdf5"

# ---- bad files: copy the good snapshot and break one thing each ----------
"$py" - "$good" "$work/bad" <<'PY' || fail "could not build the bad files"
import os, shutil, sys
import h5py, numpy as np
src, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
with open(f"{out}/not_hdf5.hdf5", "w") as f:
    f.write("x,y,z\n0,0,0\n")

def make(name, change):
    path = f"{out}/{name}.hdf5"
    shutil.copy(src, path)
    with h5py.File(path, "r+") as f:
        change(f, f["PartType0"])

def replace(g, name, data):
    # Deletes both names of a hard-linked dataset (SmoothingLength/SmoothingLengths).
    for alias in (name, name[:-1] if name.endswith("s") else None):
        if alias and alias in g:
            del g[alias]
    if data is not None:
        g[name] = data

def setval(name, index, value):
    def change(f, g):
        d = g[name][...]
        d[index] = value
        g[name][...] = d
    return change

n = len(h5py.File(src)["PartType0/Masses"])
make("no_masses", lambda f, g: replace(g, "Masses", None))
make("masses_short", lambda f, g: replace(g, "Masses", g["Masses"][:-1]))
make("coords_n_by_2", lambda f, g: replace(g, "Coordinates", g["Coordinates"][:, :2]))
vel_index = (5, 0) if h5py.File(src)["PartType0/Velocities"].ndim == 2 else 5  # 1D: N
make("nan_velocity", setval("Velocities", vel_index, np.nan))
make("inf_mass", setval("Masses", 7, np.inf))
make("zero_mass", setval("Masses", 3, 0.0))
make("negative_h", setval("SmoothingLengths", 4, -1.0))
box = float(h5py.File(src)["Header"].attrs["BoxSize"][0])
make("outside_box", setval("Coordinates", (6, 0), box + 0.5))
make("duplicate", lambda f, g: setval("Coordinates", 9, g["Coordinates"][2])(f, g))
make("no_u", lambda f, g: replace(g, "InternalEnergies", None))
make("negative_u", setval("InternalEnergies", 8, -1.0))
make("no_boxsize", lambda f, g: f["Header"].attrs.__delitem__("BoxSize"))
def empty(f, g):
    for name in list(g):
        d = g[name]
        replace(g, name, np.zeros((0,) + d.shape[1:], d.dtype))
make("zero_particles", empty)
make("no_h", lambda f, g: replace(g, "SmoothingLengths", None))
make("duplicate_ids", setval("ParticleIDs", 11, 4))
PY

b="$work/bad"
n=$("$py" -c 'import h5py, sys; print(len(h5py.File(sys.argv[1])["PartType0/Masses"]))' "$good")
# expect_bad FILE "pattern the message must match (grep -E)" [extra flags...]
expect_bad() {
  local file="$1" want="$2"; shift 2
  local out; out=$("$run" --ics "$file" --t-end 0.01 --no-plot --quiet --out "$work/bad-run" "$@" 2>&1)
  local rc=$?
  [ $rc -eq 2 ] || fail "$(basename "$file") $*: exit $rc, expected 2: $out"
  echo "$out" | grep -qF -- "$file" || fail "$(basename "$file"): message does not name the file: $out"
  echo "$out" | grep -qE -- "$want" || fail "$(basename "$file"): message does not match '$want': $out"
  [ -e "$work/bad-run/snapshot_0000.hdf5" ] && fail "$(basename "$file"): work started (a snapshot was written)"
  echo "  $(basename "$file") $*: $out" >> "$work/messages.txt"
}
expect_bad "$b/missing.hdf5" "no such file"
expect_bad "$b/not_hdf5.hdf5" "not an HDF5 file"
expect_bad "$b/no_masses.hdf5" "PartType0/Masses is missing"
expect_bad "$b/masses_short.hdf5" "PartType0/Masses is $((n - 1)), expected $n .*first bad index $((n - 1))"
expect_bad "$b/coords_n_by_2.hdf5" "PartType0/Coordinates is $n x 2, expected N x 3"
expect_bad "$b/nan_velocity.hdf5" "PartType0/Velocities.*index 5: PartType0/Velocities\[5\](\[0\])? = nan"
expect_bad "$b/inf_mass.hdf5" "PartType0/Masses.*index 7: PartType0/Masses\[7\] = inf"
expect_bad "$b/zero_mass.hdf5" "PartType0/Masses.*index 3: PartType0/Masses\[3\] = 0"
expect_bad "$b/negative_h.hdf5" "PartType0/SmoothingLengths.*index 4: .* = -1"
expect_bad "$b/outside_box.hdf5" "PartType0/Coordinates.*index 6: PartType0/Coordinates\[6\]\[0\] = 2.5 is outside \[0, 2\) \(BoxSize\[0\] = 2\)"
expect_bad "$b/duplicate.hdf5" "PartType0/Coordinates: particles 2 and 9 are at the same position"
expect_bad "$b/no_u.hdf5" "PartType0/InternalEnergies is missing"
expect_bad "$b/negative_u.hdf5" "PartType0/InternalEnergies.*index 8: .* = -1"
expect_bad "$b/no_boxsize.hdf5" "Header attribute BoxSize is missing"
expect_bad "$b/zero_particles.hdf5" "PartType0/Coordinates has zero particles"
expect_bad "$b/duplicate_ids.hdf5" "PartType0/ParticleIDs: particles 4 and 11 share the id 4"
expect_bad "$good" "PartType0/MagneticFluxDensities is missing" --mhd
# Flags that mean nothing for the scene are refused too.
out=$("$run" --ics "$good" --alpha-b 0.5 --out "$work/bad-run" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q -- "need --mhd" || fail "--alpha-b without --mhd: exit $rc: $out"
out=$("$run" --ics "$good" --sound-speed 2 --out "$work/bad-run" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q -- "--eos isothermal" || fail "--sound-speed, adiabatic: exit $rc: $out"
out=$("$run" --out "$work/bad-run" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q -- "--ics" || fail "no --ics: exit $rc: $out"

# ---- physics: sph-run on sph-sod's t = 0 snapshot is sph-sod ------------
# Not bitwise: the snapshot holds h as sph-sod's start-up density iteration
# left it (converged to h_tolerance = 1e-4), and sph-run's start-up iterates
# again from there, moving h (and rho) by a few 1e-6; the positions are also
# shifted by the box corner (-1 in sph-sod, 0 here), which changes round-off.
# Particle order and IDs agree, so densities are compared particle by particle
# to 1e-5 (measured: 3e-6 at t = 0, 1e-7 at t = 0.02).
"$run" --ics "$good" --gamma 1.4 "${sod_flags[@]}" --out "$work/rerun" > "$work/rerun.log" 2>&1 \
  || fail "sph-run on the sod snapshot failed: $(cat "$work/rerun.log")"
# Without SmoothingLengths the guess and the density iteration find the same h.
"$run" --ics "$b/no_h.hdf5" --gamma 1.4 "${sod_flags[@]}" --out "$work/rerun-no-h" \
  > "$work/rerun-no-h.log" 2>&1 || fail "sph-run without SmoothingLengths failed: $(cat "$work/rerun-no-h.log")"
# An isothermal scene needs no internal energies.
"$run" --ics "$b/no_u.hdf5" --eos isothermal --sound-speed 1 "${sod_flags[@]}" --out "$work/iso" \
  > "$work/iso.log" 2>&1 || fail "isothermal sph-run without InternalEnergies failed: $(cat "$work/iso.log")"
"$py" - "$work" <<'PY' || fail "sph-run did not reproduce sph-sod"
import json, sys
import h5py, numpy as np
w = sys.argv[1]
def load(run, k):
    with h5py.File(f"{w}/{run}/snapshot_{k:04d}.hdf5") as f:
        g = f["PartType0"]
        return {n: g[n][...] for n in ("ParticleIDs", "Densities", "Coordinates")}, f["Header"].attrs["Time"][0]
for run, tol0, tol1 in (("rerun", 1e-5, 1e-5), ("rerun-no-h", 5e-5, 5e-5)):
    for k, tol in ((0, tol0), (1, tol1)):
        a, ta = load("sod", k)
        b, tb = load(run, k)
        assert ta == tb, (run, k, ta, tb)
        assert (a["ParticleIDs"] == b["ParticleIDs"]).all(), (run, k, "particle order differs")
        rel = np.abs(b["Densities"] / a["Densities"] - 1).max()
        dx = np.abs(b["Coordinates"] - a["Coordinates"]).max()
        print(f"{run} snapshot {k} (t = {ta:g}): max |rho/rho_sod - 1| = {rel:.2e}, max |dx| = {dx:.2e}")
        assert rel < tol, (run, k, rel, tol)
s = json.load(open(f"{w}/rerun-no-h/summary.json"))
assert s["diagnostics"]["smoothing_lengths"] == "guessed", s["diagnostics"]
s = json.load(open(f"{w}/iso/summary.json"))
assert s["status"] == "ok" and s["diagnostics"]["eos"] == "isothermal", s
PY

# No dead work in sph-run's scenes (the audit of test_dead_work.sh).
for flags in "" "--eos isothermal" "--viscosity-switch cd10 --conductivity-switch tp"; do
  out=$("$run" --ics "$good" --describe --out "$work/describe" $flags 2>&1) \
    && echo "$out" | grep -q "dead work: none" || fail "sph-run --describe $flags: $out"
done

# ---- another app's MHD snapshot runs with --mhd ---------------------------
"$ot" --n 32 --t-end 0.01 --dt-out 0.01 --no-plot --quiet --threads 2 --out "$work/ot" > "$work/ot.log" 2>&1 \
  || fail "sph-orszag-tang failed: $(cat "$work/ot.log")"
"$run" --ics "$work/ot/snapshot_0000.hdf5" --mhd --clean-factor 3 --gamma 1.6666666666666667 \
  --t-end 0.01 --dt-out 0.01 --no-plot --quiet --threads 2 --out "$work/ot-rerun" > "$work/ot-rerun.log" 2>&1 \
  || fail "sph-run --mhd on the Orszag-Tang snapshot failed: $(cat "$work/ot-rerun.log")"
"$py" - "$work" <<'PY' || fail "sph-run --mhd did not follow sph-orszag-tang"
import json, sys
import h5py, numpy as np
w = sys.argv[1]
s = json.load(open(f"{w}/ot-rerun/summary.json"))
assert s["status"] == "ok" and s["dimension"] == 2 and s["diagnostics"]["mhd"], s
with h5py.File(f"{w}/ot/snapshot_0001.hdf5") as f, h5py.File(f"{w}/ot-rerun/snapshot_0001.hdf5") as g:
    a, b = f["PartType0"], g["PartType0"]
    rel = np.abs(b["Densities"][...] / a["Densities"][...] - 1).max()
    dB = np.abs(b["MagneticFluxDensities"][...] - a["MagneticFluxDensities"][...]).max()
    print(f"orszag-tang rerun: max |rho/rho_ot - 1| = {rel:.2e}, max |dB| = {dB:.2e}")
    assert rel < 1e-6 and dB < 1e-6, (rel, dB)
PY
# Without --mhd the field is ignored, with a note.
"$run" --ics "$work/ot/snapshot_0000.hdf5" --t-end 0.002 --no-plot --quiet --threads 2 --out "$work/ot-hydro" \
  > "$work/ot-hydro.log" 2>&1 || fail "hydro sph-run on the Orszag-Tang snapshot failed: $(cat "$work/ot-hydro.log")"
grep -q "without --mhd it is ignored" "$work/ot-hydro.log" || fail "no note that B is ignored"

# ---- ids from 2^63 up, and positions inside [0, BoxSize) -------------------
# A lattice at rest from x = 0: round-off gives some particles tiny negative
# velocities, and lo - 1e-17 + L used to round to x = L, outside the box.
"$py" - "$good" "$work/ids.hdf5" "$work/lattice.hdf5" <<'PY' || fail "could not build the id and lattice files"
import shutil, sys
import h5py, numpy as np
good, ids, lattice = sys.argv[1:4]
shutil.copy(good, ids)
with h5py.File(ids, "r+") as f:
    n = f["PartType0/ParticleIDs"].shape[0]
    del f["PartType0/ParticleIDs"]
    f["PartType0/ParticleIDs"] = np.uint64(2**63) + np.arange(n, dtype=np.uint64)[::-1]
side = 32
x, y = np.meshgrid(np.arange(side) / side, np.arange(side) / side, indexing="ij")
with h5py.File(lattice, "w") as f:
    h = f.create_group("Header")
    h.attrs["BoxSize"] = np.array([1.0, 1.0, 1.0])
    h.attrs["Dimension"] = np.array([2], dtype=np.int32)
    f.create_group("RuntimePars").attrs["PeriodicBoundariesOn"] = np.array([1], dtype=np.int32)
    g = f.create_group("PartType0")
    n = side * side
    g["Coordinates"] = np.stack([x.ravel(), y.ravel(), np.zeros(n)], axis=1)
    g["Velocities"] = np.zeros((n, 3))
    g["Masses"] = np.full(n, 1.0 / n)
    g["InternalEnergies"] = np.full(n, 1.5)
PY
"$run" --ics "$work/ids.hdf5" --gamma 1.4 "${sod_flags[@]}" --out "$work/ids-run" > "$work/ids.log" 2>&1 \
  || fail "ParticleIDs from 2^63 up were refused: $(tail -3 "$work/ids.log")"
"$run" --ics "$work/lattice.hdf5" --gamma 1.4 --t-end 0.2 --dt-out 0.02 --no-plot --quiet --threads 2 \
  --out "$work/lattice-run" > "$work/lattice.log" 2>&1 || fail "the lattice run failed: $(tail -3 "$work/lattice.log")"
"$py" - "$work" <<'PY' || fail "ids or positions are not what was given"
import glob, sys
import h5py, numpy as np
w = sys.argv[1]
with h5py.File(f"{w}/ids.hdf5") as f, h5py.File(f"{w}/ids-run/snapshot_0001.hdf5") as g:
    a, b = f["PartType0/ParticleIDs"][...], g["PartType0/ParticleIDs"][...]
    assert b.dtype == np.uint64 and sorted(a) == sorted(b), (b.dtype, b[:3])
outside = 0
for path in sorted(glob.glob(f"{w}/lattice-run/snapshot_*.hdf5")) + [f"{w}/lattice-run/checkpoint.hdf5"]:
    with h5py.File(path) as f:
        box = f["Header"].attrs["BoxSize"]
        x = f["PartType0/Coordinates"][...]
        outside += int(((x[:, :2] < 0) | (x[:, :2] >= box[:2])).sum())
print(f"lattice at rest: {outside} coordinates outside [0, BoxSize) in 11 snapshots and the checkpoint")
assert outside == 0
PY

echo "messages:"; cat "$work/messages.txt" 2>/dev/null
if [ $failures -eq 0 ]; then echo "test_sph_run: all checks passed"; else echo "test_sph_run: $failures failures"; exit 1; fi
