#!/usr/bin/env bash
# Restarts are bitwise: for every app, 20 steps straight and 10 steps +
# --restart + 10 more give identical state (every dataset of the final
# checkpoint, energy.csv byte for byte). Then the ways a run can be stopped:
# SIGINT (checkpoint, summary "interrupted", timing table, exit 130) and
# SIGKILL at random moments with frequent checkpoints; either way a restart
# ends in the same state as the uninterrupted run.
#
#   test_restart.sh BIN_DIR COMPARE_SCRIPT WORK
set -u
bin="$1"; compare="$2"; work="$3"
py=/usr/bin/python3
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
quiet=(--no-plot --quiet --threads 2)

# name | app | its flags (small, a few seconds at most)
cases=(
  "sod|sph-sod|--n 200 --viscosity-switch cd10 --conductivity-switch tp"
  "sod3d|sph-sod|--dim 3 --n 32 --kernel wendland-c2 --hfact 1.7"
  "brio-wu|sph-brio-wu|--n 200 --resistivity-switch tp13"
  "ryu-jones|sph-ryu-jones|--case 2a --n 216 --resistivity-switch pm05"
  "alfven2d|sph-alfven-wave|--n 16 --viscosity-switch mm97"
  "alfven3d|sph-alfven-wave|--dim 3 --n 12"
  "orszag-tang|sph-orszag-tang|--n 24"
  "kelvin-helmholtz|sph-kelvin-helmholtz|--n 24 --viscosity-switch tp --conductivity-switch price08"
  "kh-mhd|sph-kelvin-helmholtz|--n 24 --mhd --bx 0.1"
  "turbulence|sph-turbulence|--n 10"
  "turbulence-subcycled|sph-turbulence|--n 10 --clean-subcycles 3 --timesteps global"
  "turbulence-hydro|sph-turbulence|--n 8 --mhd off --viscosity-switch mm97 --drive-update 0.01"
  "sedov-mhd|sph-sedov|--n 12 --mhd"
  "noh|sph-noh|--n 20 --viscosity-switch cd10"
  "gresho|sph-gresho|--n 16"
  "field-loop|sph-field-loop|--n 16 --resistive-signal fast"
  "field-decades|sph-field-decades|--n 8 --resistivity-switch const"
  "mhd-blast|sph-mhd-blast|--n 16 --no-tensile-correction --resistivity-switch pm05"
  "shock-tube|sph-shock-tube|--dim 2 --n 40 --mach 10 --mhd --plasma-beta 1e-3 --perturbation 0.05"
)
for c in "${cases[@]}"; do
  IFS='|' read -r name app flags <<< "$c"
  read -ra f <<< "$flags"
  d="$work/$name"
  "$bin/$app" "${f[@]}" "${quiet[@]}" --max-steps 20 --out "$d/straight" > "$d.straight.log" 2>&1 \
    || { fail "$name: the straight run failed: $(tail -3 "$d.straight.log")"; continue; }
  "$bin/$app" "${f[@]}" "${quiet[@]}" --max-steps 10 --out "$d/split" > "$d.first.log" 2>&1 \
    || { fail "$name: the first half failed: $(tail -3 "$d.first.log")"; continue; }
  # The second half reads its configuration from the checkpoint alone.
  "$bin/$app" --restart "$d/split/checkpoint.hdf5" --max-steps 20 "${quiet[@]}" > "$d.second.log" 2>&1 \
    || { fail "$name: the restart failed: $(tail -3 "$d.second.log")"; continue; }
  why=$("$py" "$compare" "$d/straight/checkpoint.hdf5" "$d/split/checkpoint.hdf5") \
    || fail "$name: 20 steps straight and 10 + restart + 10 differ: $why"
  cmp -s "$d/straight/energy.csv" "$d/split/energy.csv" || fail "$name: energy.csv differs after the restart"
  steps_of() { "$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" "$1"; }
  steps=$(steps_of "$d/split/summary.json"); want=$(steps_of "$d/straight/summary.json")
  [ "$steps" = "$want" ] && [ "$steps" -gt 10 ] || fail "$name: the restarted run ended at step $steps, not $want"
  # The stability record spans the restart (the checkpoint carries it).
  stability_of() { "$py" -c "import json,sys; print(json.dumps(json.load(open(sys.argv[1]))['stability'], sort_keys=True))" "$1"; }
  [ "$(stability_of "$d/split/summary.json")" = "$(stability_of "$d/straight/summary.json")" ] \
    || fail "$name: the stability record differs after the restart: $(stability_of "$d/split/summary.json") vs $(stability_of "$d/straight/summary.json")"
  echo "$name: 20 steps straight = 10 + restart + 10, bitwise"
done

# A restart into another folder continues there: the same final state.
"$bin/sph-sod" --restart "$work/sod/split/checkpoint.hdf5" --max-steps 20 --out "$work/sod/elsewhere" \
  "${quiet[@]}" > "$work/sod.elsewhere.log" 2>&1 || fail "a restart into a new folder failed: $(tail -3 "$work/sod.elsewhere.log")"
why=$("$py" "$compare" "$work/sod/straight/checkpoint.hdf5" "$work/sod/elsewhere/checkpoint.hdf5") \
  || fail "a restart into a new folder differs: $why"
cmp -s "$work/sod/straight/energy.csv" "$work/sod/elsewhere/energy.csv" \
  || fail "a restart into a new folder: energy.csv lacks the rows before the checkpoint"

# A restart refuses to change the physics, and a checkpoint of another app.
d="$work/sod/split"
out=$("$bin/sph-sod" --restart "$d/checkpoint.hdf5" --alpha 0.5 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q -- "--alpha" || fail "--restart with --alpha: rc $rc: $out"
out=$("$bin/sph-brio-wu" --restart "$d/checkpoint.hdf5" "${quiet[@]}" --out "$work/other" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "sph-sod" || fail "sph-brio-wu restarting sph-sod's checkpoint: rc $rc: $out"
out=$("$bin/sph-sod" --restart "$work/nothing.hdf5" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "nothing.hdf5" || fail "--restart of a missing file: rc $rc: $out"
[ -e "$work/other" ] && fail "a refused restart created its --out folder"

# sph-run restarts too (its checkpoint records --ics; the file is read again).
"$bin/sph-run" --ics "$work/sod/straight/snapshot_0000.hdf5" --gamma 1.4 "${quiet[@]}" --max-steps 20 \
  --out "$work/run/straight" > "$work/run.log" 2>&1 || fail "sph-run straight failed: $(tail -3 "$work/run.log")"
"$bin/sph-run" --ics "$work/sod/straight/snapshot_0000.hdf5" --gamma 1.4 "${quiet[@]}" --max-steps 10 \
  --out "$work/run/split" >> "$work/run.log" 2>&1 || fail "sph-run first half failed: $(tail -3 "$work/run.log")"
"$bin/sph-run" --restart "$work/run/split/checkpoint.hdf5" --max-steps 20 "${quiet[@]}" >> "$work/run.log" 2>&1 \
  || fail "sph-run restart failed: $(tail -3 "$work/run.log")"
why=$("$py" "$compare" "$work/run/straight/checkpoint.hdf5" "$work/run/split/checkpoint.hdf5") \
  || fail "sph-run: 20 steps straight and 10 + restart + 10 differ: $why"

# ---- output folders --------------------------------------------------------
d="$work/sod/straight"
before=$(md5sum "$d/config.toml" "$d/energy.csv" | md5sum)
out=$("$bin/sph-sod" --n 200 "${quiet[@]}" --out "$d" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q -- "--overwrite" || fail "a rerun into another run's folder: rc $rc: $out"
# Bad input never touches a folder, not even with --overwrite.
out=$("$bin/sph-sod" --n 201 "${quiet[@]}" --out "$d" --overwrite 2>&1); rc=$?
[ $rc -eq 2 ] || fail "--n 201 (bad input) exited $rc: $out"
[ "$(md5sum "$d/config.toml" "$d/energy.csv" | md5sum)" = "$before" ] \
  || fail "a run refused as bad input changed the folder it was refused for"
"$bin/sph-sod" --n 104 "${quiet[@]}" --out "$work/fresh-bad" --alpha nan > /dev/null 2>&1
[ -e "$work/fresh-bad" ] && fail "a run refused as bad input created its --out folder"
# --overwrite replaces the old run's files, keeps a file no run wrote, and a
# killed writer's temporary of a run file goes.
touch "$d/snapshot_0099.hdf5" "$d/energy.csv.tmp.999999" "$d/notes.txt"
"$bin/sph-sod" --n 104 --t-end 0.01 --dt-out 0.01 "${quiet[@]}" --out "$d" --overwrite > /dev/null 2>&1 \
  || fail "--overwrite run failed"
[ -e "$d/snapshot_0099.hdf5" ] || fail "--overwrite removed snapshot_0099.hdf5, which no run wrote"
[ -e "$d/energy.csv.tmp.999999" ] && fail "a stale temporary file was not removed"
[ -e "$d/notes.txt" ] || fail "--overwrite removed a file that is not the run's (notes.txt)"
grep -q "^n=104" "$d/config.toml" || fail "--overwrite did not write the new config.toml"

# ---- SIGINT and SIGKILL on a run of a few seconds ------------------------
long=(--n 48 --t-end 0.5 --dt-out 0.1 "${quiet[@]}")
"$bin/sph-orszag-tang" "${long[@]}" --out "$work/whole" > "$work/whole.log" 2>&1 \
  || fail "the uninterrupted run failed: $(tail -3 "$work/whole.log")"
final=snapshot_0005.hdf5
[ -s "$work/whole/$final" ] || fail "the uninterrupted run wrote no $final"

"$bin/sph-orszag-tang" "${long[@]}" --out "$work/int" > "$work/int.log" 2>&1 &
pid=$!
sleep 1.5
kill -INT $pid
wait $pid; rc=$?
if [ $rc -eq 0 ]; then
  echo "note: the run ended before SIGINT arrived; the SIGINT checks are skipped"
else
  [ $rc -eq 130 ] || fail "SIGINT: exit $rc, not 130"
  grep -q "interrupted by SIGINT" "$work/int.log" || fail "SIGINT: no message: $(tail -3 "$work/int.log")"
  grep -q "us/part/step" "$work/int.log" || fail "SIGINT: no timing table"
  "$py" - "$work/int" <<'PY' || fail "SIGINT: summary.json is not marked interrupted"
import json, sys
s = json.load(open(f"{sys.argv[1]}/summary.json"))
assert s["status"] == "interrupted", s["status"]
PY
  "$bin/sph-orszag-tang" --restart "$work/int/checkpoint.hdf5" "${quiet[@]}" > "$work/int2.log" 2>&1 \
    || fail "restart after SIGINT failed: $(tail -3 "$work/int2.log")"
  why=$("$py" "$compare" "$work/whole/$final" "$work/int/$final") \
    || fail "SIGINT + restart differs from the uninterrupted run: $why"
  cmp -s "$work/whole/energy.csv" "$work/int/energy.csv" || fail "SIGINT + restart: energy.csv differs"
  echo "SIGINT: exit 130, summary interrupted, restart bitwise equal to the uninterrupted run"
fi

# SIGKILL three times at random moments, with a checkpoint every ~0.1 s of wall time.
kill_dir="$work/kill"
"$bin/sph-orszag-tang" "${long[@]}" --checkpoint-every 0.0015 --out "$kill_dir" > "$work/kill.log" 2>&1 &
pid=$!
for k in 1 2 3; do
  sleep "0.$((RANDOM % 6 + 4))"
  kill -KILL $pid 2> /dev/null
  wait $pid 2> /dev/null
  [ -s "$kill_dir/checkpoint.hdf5" ] || { fail "no checkpoint after SIGKILL $k"; break; }
  "$bin/sph-orszag-tang" --restart "$kill_dir/checkpoint.hdf5" --checkpoint-every 0.0015 "${quiet[@]}" \
    >> "$work/kill.log" 2>&1 &
  pid=$!
done
wait $pid || fail "the last restart after SIGKILL failed: $(tail -3 "$work/kill.log")"
why=$("$py" "$compare" "$work/whole/$final" "$kill_dir/$final") \
  || fail "SIGKILL x3 + restarts differ from the uninterrupted run: $why"
cmp -s "$work/whole/energy.csv" "$kill_dir/energy.csv" || fail "SIGKILL + restarts: energy.csv differs"
ls "$kill_dir" | grep -q '\.tmp\.' && fail "a killed writer's temporary file was not cleaned up"
echo "SIGKILL x3 with restarts: $(grep -c . "$kill_dir/energy.csv") energy.csv lines, final state bitwise equal"

[ $failures -eq 0 ] && echo "test_restart: all checks passed"
exit $((failures > 0))
