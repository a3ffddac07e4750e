#!/usr/bin/env bash
# sph-sod as a user runs it: --help, bad input (clear message, non-zero exit),
# the outputs of a short run (snapshots, energy.csv, summary.json, config,
# trace), and yt opening a 3D snapshot.
set -u
app="$1"; yt_script="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_error() { # expect_error "words the message must contain" args...: exit 2 (bad input)
  local want="$1"; shift
  local out; out=$("$app" "$@" --out "$work/bad" 2>&1); local rc=$?
  [ $rc -eq 2 ] || fail "'$*' exited $rc, not 2"
  echo "$out" | grep -qi -- "$want" || fail "'$*' did not mention '$want': $out"
}

"$app" --help | grep -q -- "--kernel" || fail "--help does not list --kernel"
"$app" --help | grep -q "particles per unit length" || fail "--help does not explain --n"
expect_error "--kernel" --kernel gaussian
expect_error "--n" --n -5
expect_error "--n" --n 0
expect_error "--t-end" --t-end 0
expect_error "--gamma" --gamma 1.0
expect_error "--n" --n 40
expect_error "missing.toml" --config "$work/missing.toml"
expect_error "--schedule" --schedule sometimes
# NaN and Inf pass no range; numbers print short; integers say so.
expect_error "--t-end: nan is not a finite number" --t-end nan
expect_error "--dt-out: nan is not a finite number" --dt-out nan
expect_error "--courant: nan is not a finite number" --courant nan
expect_error "--alpha: nan is not a finite number" --alpha nan
expect_error "--gamma: inf is not a finite number" --gamma inf
expect_error "--t-end: 0 is not > 0" --t-end 0
expect_error "--n: abc is not an integer" --n abc
expect_error "--hfact: 100 is not in \[0, 3\]" --hfact 100
expect_error "--block-size: -1 is not in" --block-size -1
# Input that used to exit 4 (std::bad_alloc) or run a different problem.
expect_error "--n: 100000000000 is not in" --n 100000000000
expect_error "MemAvailable" --n 900000000
expect_error "--dim 3" --dim 3 --n 4
expect_error "nearest valid --n: 96 or 104" --n 100
expect_error "--max-snapshots 1000" --dt-out 1e-300
expect_error "--alpha-min 0.2 has no effect with --viscosity-switch const" --alpha-min 0.2
expect_error "--alpha-min (0.6) must not exceed --alpha-max (0.5)" --viscosity-switch cd10 --alpha-min 0.6 --alpha-max 0.5
# Config files: misspelt keys, sections, duplicates, garbage, binary, malformed values.
printf 'viscosity-swich = "cd10"\n' > "$work/typo.toml"
expect_error "unknown key 'viscosity-swich'; did you mean 'viscosity-switch'" --config "$work/typo.toml"
expect_error "typo.toml:1" --config "$work/typo.toml"
printf '[numerics]\ncourant = 0.2\n' > "$work/section.toml"
expect_error "unknown section \[numerics\]" --config "$work/section.toml"
printf 't-end = 0.01\nt-end = 0.02\n' > "$work/twice.toml"
expect_error "key 't-end' is given twice" --config "$work/twice.toml"
printf 'hello world\n' > "$work/garbage.toml"
expect_error "not a 'key = value' line" --config "$work/garbage.toml"
head -c 2000 "$app" > "$work/binary.toml"
expect_error "not a text config file" --config "$work/binary.toml"
printf 't-end = 0.01kernel = "cubic"\n' > "$work/malformed.toml"
expect_error "the value of 't-end' is malformed" --config "$work/malformed.toml"

# A short run with every output.
"$app" --n 160 --t-end 0.05 --dt-out 0.025 --out "$work/run" --trace "$work/run/trace.json" \
  --no-plot --quiet > "$work/run.log" 2>&1 || fail "short run failed: $(cat "$work/run.log")"
for f in snapshot_0000.hdf5 snapshot_0001.hdf5 snapshot_0002.hdf5 energy.csv summary.json config.toml trace.json; do
  [ -s "$work/run/$f" ] || fail "missing output $f"
done
ls "$work/run" | grep -q '\.tmp\.' && fail "a temporary file was left behind"
grep -q "us/part/step" "$work/run.log" || fail "no timing table printed"
/usr/bin/python3 - "$work/run" <<'PY' || fail "outputs are not what a user expects"
import json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
assert s["status"] == "ok", s
for k in ("app", "particles", "steps", "threads", "wall_seconds", "timing", "diagnostics"):
    assert k in s, k
assert s["diagnostics"]["l1_density"] > 0
stages = {st["stage"] for st in s["timing"]["stages"]}
assert stages >= {"density", "forces", "integrate"}, stages
# Constant alpha, no conduction switch: nothing asks for a gradient or a switch update.
assert not stages & {"gradients", "switches"}, stages
t = json.load(open(f"{d}/trace.json"))
ev = t["traceEvents"]
assert ev and all(e["ph"] == "X" and "tid" in e and e["dur"] >= 0 for e in ev)
assert {e["name"] for e in ev} >= {"density", "forces", "neighbours", "drift"}, {e["name"] for e in ev}
# The phases outside the graph: one event each, on the calling thread, with the step.
drifts = [e for e in ev if e["name"] == "drift"]
assert len(drifts) == s["steps"], (len(drifts), s["steps"])
assert sorted(e["args"]["step"] for e in drifts) == list(range(s["steps"])), drifts
assert sum(e["name"] == "neighbours" for e in ev) == s["neighbour_rebuilds"]
rows = open(f"{d}/energy.csv").read().splitlines()
assert rows[0].startswith("time,step,kinetic,thermal,total"), rows[0]
assert len(rows) > 3
assert "timestep_bins" not in s, "the bins are reported only with --timestep-bins"
PY

# --timestep-bins: the bins at the end hold every particle, individual steps
# would take no more updates than global ones, and the cost is in the table.
"$app" --n 160 --t-end 0.05 --out "$work/bins" --timestep-bins --no-plot --quiet --no-snapshots \
  > "$work/bins.log" 2>&1 || fail "--timestep-bins run failed: $(cat "$work/bins.log")"
grep -q "^timestep bins: individual steps would take" "$work/bins.log" \
  || fail "--timestep-bins printed no estimate: $(cat "$work/bins.log")"
/usr/bin/python3 - "$work/bins/summary.json" <<'PY' || fail "--timestep-bins summary is wrong"
import json, sys
s = json.load(open(sys.argv[1]))
b = s["timestep_bins"]
assert sum(b["histogram_last_step"]) == s["particles"], b
assert b["update_ratio_estimate"] >= 1.0, b
assert b["particle_updates_global"] == s["particles"] * s["steps"], (b, s["steps"])
assert "timestep bins" in {st["stage"] for st in s["timing"]["stages"]}
PY

# --timesteps individual: the tube's density L1 against the exact solution
# within 10 % of the global-step run's (bound set before the runs), with fewer
# particle updates, and every energy row at a time all particles share.
for mode in global individual; do
  flag="--timesteps $mode"
  "$app" --n 400 --out "$work/steps-$mode" --no-plot --quiet --no-snapshots $flag \
    > "$work/steps-$mode.log" 2>&1 || fail "$mode-step Sod failed: $(cat "$work/steps-$mode.log")"
done
grep -q "^individual timesteps: [0-9]* substeps" "$work/steps-individual.log" \
  || fail "--timesteps individual printed no substep summary"
/usr/bin/python3 - "$work/steps-global/summary.json" "$work/steps-individual/summary.json" <<'PY' \
  || fail "individual timesteps lost the tube's accuracy or saved nothing"
import json, sys
g, i = (json.load(open(p)) for p in sys.argv[1:3])
lg, li = g["diagnostics"]["l1_density"], i["diagnostics"]["l1_density"]
assert abs(li - lg) <= 0.1 * lg, (lg, li)
assert g["particle_updates"] == g["particles"] * g["steps"], g["particle_updates"]
assert i["particle_updates"] < g["particle_updates"], (i["particle_updates"], g["particle_updates"])
assert abs(i["t_end"] - g["t_end"]) < 1e-12, (i["t_end"], g["t_end"])
assert (g["timesteps"], i["timesteps"]) == ("global", "individual"), (g["timesteps"], i["timesteps"])
assert sum(i["timestep_occupancy"]) == i["particles"], i["timestep_occupancy"]
PY

# A --trace file that cannot be written is refused at start, before any step.
expect_refused() { # expect_refused "words the message must contain" trace-path
  local out; out=$("$app" --n 160 --t-end 0.05 --out "$work/refused" --no-plot --quiet --trace "$2" 2>&1)
  local rc=$?
  [ $rc -eq 2 ] || [ $rc -eq 4 ] || fail "--trace $2 exited $rc, not 2 or 4: $out"
  echo "$out" | grep -qF -- "$1" || fail "--trace $2 did not mention '$1': $out"
  [ -e "$work/refused/snapshot_0000.hdf5" ] && fail "--trace $2 was refused only after stepping"
  rm -rf "$work/refused"
}
expect_refused "$work/no/such/folder/trace.json" "$work/no/such/folder/trace.json"
expect_refused "/dev/full" /dev/full # never replaced by a rename
[ -c /dev/full ] || fail "/dev/full is no longer a character device"
if [ "$(id -u)" -ne 0 ]; then # root ignores folder permissions
  mkdir -p "$work/read-only" && chmod 555 "$work/read-only"
  expect_refused "$work/read-only/trace.json" "$work/read-only/trace.json"
  # An --out folder that cannot be created: exit 4, naming it.
  out=$("$app" --n 160 --t-end 0.05 --out "$work/read-only/run" --no-plot --quiet 2>&1); rc=$?
  [ $rc -eq 4 ] || fail "--out in a read-only folder exited $rc, not 4: $out"
  echo "$out" | grep -qF -- "$work/read-only/run" || fail "read-only --out not named: $out"
  chmod 755 "$work/read-only"
else
  echo "test_cli: running as root: the read-only folder checks are skipped"
fi

# A file-size limit (ulimit -f, like a full disk: every write past it fails
# with EFBIG) during the first snapshot: a clean exit 4 naming the snapshot,
# no core dump (139), no temporary left, and summary.json still written.
# SIGXFSZ is ignored by the app itself; the trap makes sure of it here.
out=$( (trap '' XFSZ; ulimit -c 0; ulimit -f 16; exec "$app" --n 160 --t-end 0.05 --dt-out 0.025 \
        --out "$work/full" --no-plot --quiet) 2>&1); rc=$?
[ $rc -eq 4 ] || fail "a snapshot past the file-size limit exited $rc, not 4: $out"
echo "$out" | grep -qF -- "$work/full/snapshot_0000.hdf5" || fail "the failed snapshot is not named: $out"
echo "$out" | grep -qi "file too large" || fail "the failed write does not say why: $out"
ls "$work/full" | grep -q '\.tmp\.' && fail "a failed write left a temporary file: $(ls "$work/full")"
[ -e "$work/full/snapshot_0000.hdf5" ] && fail "a half-written snapshot was left"
/usr/bin/python3 -c "
import json, sys
s = json.load(open(sys.argv[1]))
assert s['status'] == 'io_error' and 'snapshot_0000.hdf5' in s['error'], s
" "$work/full/summary.json" || fail "summary.json after the failed write is missing or wrong"

# The resolved configuration reproduces the run when read back.
# The resolved configuration reproduces the run when read back, and --dt-out
# above the snapshot limit runs with --max-snapshots raised.
"$app" --n 64 --t-end 0.0012 --dt-out 1e-6 --max-snapshots 1201 --no-snapshots --out "$work/many" \
  --no-plot --quiet > /dev/null 2>&1 || fail "--max-snapshots did not raise the snapshot limit"
"$app" --config "$work/run/config.toml" --out "$work/rerun" --trace "" --quiet --no-plot > /dev/null 2>&1 \
  || fail "rerun from the written config failed"
cmp -s <(grep -v wall "$work/run/energy.csv") <(grep -v wall "$work/rerun/energy.csv") \
  || fail "rerun from config.toml gave a different energy.csv"

# yt opens a 3D snapshot (yt 4.1 indexes only 3D particle data).
"$app" --dim 3 --n 32 --t-end 0.01 --dt-out 0.01 --out "$work/run3d" --no-plot --quiet > /dev/null 2>&1 \
  || fail "3D run failed"
n3=$(/usr/bin/python3 -c "import json;print(json.load(open('$work/run3d/summary.json'))['particles'])")
/usr/bin/python3 "$yt_script" "$work/run3d/snapshot_0001.hdf5" "$n3" "2.0,0.5,0.5" || fail "yt could not open the 3D snapshot"

if [ $failures -eq 0 ]; then echo "test_cli: all checks passed"; else echo "test_cli: $failures failures"; exit 1; fi
