#!/usr/bin/env bash
# sph-brio-wu as a user runs it: MHD flags, bad input, and the MHD outputs.
set -u
app="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
expect_error() {
  local want="$1"; shift
  local out; out=$("$app" "$@" --out "$work/bad" 2>&1); local rc=$?
  [ $rc -eq 2 ] || fail "'$*' exited $rc, not 2"
  echo "$out" | grep -qi -- "$want" || fail "'$*' did not mention '$want': $out"
}
"$app" --help | grep -q -- "--resistivity-switch" || fail "--help does not list --resistivity-switch"
expect_error "--resistivity-switch" --resistivity-switch magic
expect_error "--alpha-b-min" --alpha-b-min 0.5 --alpha-b-max 0.1
expect_error "--alpha-b" --alpha-b -1
expect_error "--alpha-b-max: nan is not a finite number" --alpha-b-max nan
expect_error "--clean-factor: inf is not a finite number" --clean-factor inf
expect_error "--alpha-b-min 0.1 has no effect with --resistivity-switch const" --resistivity-switch const --alpha-b-min 0.1
expect_error "--alpha-b 0.5 has no effect with --resistivity-switch tp13" --alpha-b 0.5
expect_error "--sigma 0.5 has no effect with --no-cleaning" --no-cleaning --sigma 0.5
expect_error "nearest valid --n: 800 or 808" --n 804
printf 'resistivity-swich = "pm05"\n' > "$work/typo.toml"
expect_error "did you mean 'resistivity-switch'" --config "$work/typo.toml"

"$app" --n 320 --t-end 0.02 --dt-out 0.01 --out "$work/run" --quiet > "$work/run.log" 2>&1 \
  || fail "short run failed: $(cat "$work/run.log")"
grep -q "Brio-Wu plateaus" "$work/run.log" || fail "no plateau table printed"
[ -s "$work/run/brio-wu.png" ] || fail "no plot written"
/usr/bin/python3 - "$work/run" <<'PY' || fail "MHD outputs are not what a user expects"
import json, sys
import h5py
d = sys.argv[1]
with h5py.File(f"{d}/snapshot_0002.hdf5") as f:
    g = f["PartType0"]
    for name in ("MagneticFluxDensities", "DednerScalarsOverCleaningSpeeds", "MagneticDivergences",
                 "ResistivityParameters", "Velocities"):
        assert name in g, name
    assert g["MagneticFluxDensities"].shape[1] == 3
    assert abs(g["MagneticFluxDensities"][0, 0] - 0.75) < 1e-3
head = open(f"{d}/energy.csv").readline().strip().split(",")
for col in ("magnetic", "cross_helicity", "divb_error_mean", "divb_error_max", "alpha_b_mean",
            "alpha_b_max", "psi_energy"):
    assert col in head, col
s = json.load(open(f"{d}/summary.json"))
assert s["status"] == "ok" and s["diagnostics"]["plateaus"], s
stages = {st["stage"] for st in s["timing"]["stages"]}
assert "gradients" in stages, stages  # |grad B| for the Tricco-Price switch
PY

# --no-cleaning: no psi field, no psi terms, no psi column.
"$app" --n 320 --t-end 0.02 --dt-out 0.01 --out "$work/nocl" --quiet --no-plot --no-cleaning \
  > "$work/nocl.log" 2>&1 || fail "--no-cleaning run failed: $(cat "$work/nocl.log")"
/usr/bin/python3 - "$work/nocl" <<'PY' || fail "--no-cleaning still carries cleaning"
import sys
import h5py
d = sys.argv[1]
with h5py.File(f"{d}/snapshot_0002.hdf5") as f:
    assert "DednerScalarsOverCleaningSpeeds" not in f["PartType0"]
    assert "MagneticDivergences" in f["PartType0"]
head = open(f"{d}/energy.csv").readline().strip().split(",")
assert "psi_energy" not in head and "divb_error_mean" in head, head
PY
# --timesteps individual: the plateaus against Brio & Wu's values no worse
# than 10 % above the global-step run's mean relative error (bound set
# before the runs; no exact solution to take an L1 against), in fewer
# particle updates.
for mode in global individual; do
  "$app" --timesteps $mode --out "$work/steps-$mode" --quiet --no-plot --no-snapshots \
    > "$work/steps-$mode.log" 2>&1 || fail "$mode-step Brio-Wu failed: $(cat "$work/steps-$mode.log")"
done
/usr/bin/python3 - "$work/steps-global/summary.json" "$work/steps-individual/summary.json" <<'PY' \
  || fail "individual timesteps lost Brio-Wu's accuracy or saved nothing"
import json, sys
g, i = (json.load(open(p)) for p in sys.argv[1:3])
mean = lambda s: sum(p["relative_error"] for p in s["diagnostics"]["plateaus"]) / len(s["diagnostics"]["plateaus"])
print(f"Brio-Wu mean plateau error: global {mean(g):.4f}, individual {mean(i):.4f}; "
      f"updates {g['particle_updates']:.0f} and {i['particle_updates']:.0f}")
assert mean(i) <= 1.1 * mean(g), (mean(g), mean(i))
assert i["particle_updates"] < g["particle_updates"], (g["particle_updates"], i["particle_updates"])
PY
if [ $failures -eq 0 ]; then echo "test_mhd_cli: all checks passed"; else echo "test_mhd_cli: $failures failures"; exit 1; fi
