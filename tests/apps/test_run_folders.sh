#!/usr/bin/env bash
# Runs never lose a user's files (issue 28):
#   - two runs into one folder: the second is refused (exit 2, naming the
#     first's process) while the first runs, --overwrite included, and the
#     first's files stay whole and its own; a killed run leaves no lock;
#   - --overwrite removes exactly the files of the folder's manifest, never a
#     user's own, and never a file the run reads (--ics, --config);
#   - a moved or copied run folder restarts where it lies now;
#   - another app's config.toml is refused, naming both apps;
#   - a kernel support too large for the periodic box is bad input (exit 2,
#     naming --hfact and --n, no folder); --out '' is refused.
#
#   test_run_folders.sh BIN_DIR COMPARE_SCRIPT WORK
set -u
bin="$1"; compare="$2"; work="$3"
py=/usr/bin/python3
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
quiet=(--no-plot --quiet --threads 1)
md5() { md5sum "$@" | md5sum; }

# Waits (up to 60 s) until the run in folder $1 has written its first energy row.
wait_started() {
  for _ in $(seq 600); do
    [ -s "$1/energy.csv" ] && [ "$(grep -c . "$1/energy.csv")" -ge 2 ] && return 0
    sleep 0.1
  done
  return 1
}

# ---- two runs into one folder ---------------------------------------------
long=(--n 64 --t-end 3 --dt-out 0.5 "${quiet[@]}")
d="$work/shared"
"$bin/sph-gresho" "${long[@]}" --out "$d" > "$work/a.log" 2>&1 &
pid_a=$!
wait_started "$d" || fail "the first run did not start: $(tail -3 "$work/a.log")"
out=$("$bin/sph-gresho" "${long[@]}" --alpha 0.5 --out "$d" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "a second run into a live run's folder exited $rc, not 2: $out"
echo "$out" | grep -q "in use by another run (sph-gresho, pid $pid_a)" \
  || fail "the refusal does not name the live run's process $pid_a: $out"
out=$("$bin/sph-gresho" "${long[@]}" --alpha 0.5 --out "$d" --overwrite 2>&1); rc=$?
[ $rc -eq 2 ] || fail "--overwrite into a live run's folder exited $rc, not 2: $out"
echo "$out" | grep -q "pid $pid_a" || fail "--overwrite's refusal does not name pid $pid_a: $out"
kill -0 $pid_a 2> /dev/null || fail "the first run was no longer running when the others were refused"
wait $pid_a || fail "the first run failed: $(tail -3 "$work/a.log")"
# Its files are whole and its own: one configuration, one run's rows, a checkpoint that restarts.
grep -q '^alpha=1$' "$d/config.toml" || fail "config.toml is not the first run's: $(grep '^alpha' "$d/config.toml")"
"$py" - "$d" <<'PY' || fail "the first run's files are not consistent"
import json, sys, csv
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
assert s["status"] == "ok" and s["parameters"]["alpha"] == "1", (s["status"], s["parameters"]["alpha"])
rows = list(csv.DictReader(open(f"{d}/energy.csv")))
steps = [int(r["step"]) for r in rows]
assert steps == list(range(len(steps))), "energy.csv rows are not one run's steps"
assert len(steps) == s["steps"] + 1, (len(steps), s["steps"])
assert len(s["outputs"]) == 7, s["outputs"]
PY

# Both started at once: exactly one runs, the other is refused.
d="$work/race"
"$bin/sph-gresho" "${long[@]}" --out "$d" > "$work/race1.log" 2>&1 &
p1=$!
"$bin/sph-gresho" "${long[@]}" --alpha 0.5 --out "$d" > "$work/race2.log" 2>&1 &
p2=$!
wait $p1; r1=$?; wait $p2; r2=$?
{ [ $r1 -eq 0 ] && [ $r2 -eq 2 ]; } || { [ $r1 -eq 2 ] && [ $r2 -eq 0 ]; } \
  || fail "two runs started together exited $r1 and $r2, not 0 and 2"

# A killed run leaves no lock: its folder is another run's files, not "in use".
d="$work/killed"
"$bin/sph-gresho" "${long[@]}" --checkpoint-every 0.002 --out "$d" > "$work/k.log" 2>&1 &
pid=$!
wait_started "$d" && sleep 0.5
kill -KILL $pid; wait $pid 2> /dev/null
out=$("$bin/sph-gresho" "${long[@]}" --out "$d" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "holds another run's files" \
  || fail "after SIGKILL the folder should hold another run's files (exit 2): rc $rc: $out"
echo "$out" | grep -q "in use" && fail "a killed run left its folder locked: $out"

# ---- --overwrite beside a user's files ---------------------------------------
d="$work/mine"
"$bin/sph-sod" --n 200 --t-end 0.02 --dt-out 0.01 "${quiet[@]}" --out "$d" > /dev/null 2>&1 \
  || fail "the sph-sod run failed"
for f in results.csv Figure1.png trace.json energy_old.csv snapshot_backup.hdf5; do
  echo "the user's own $f" > "$d/$f"
done
user_sum=$(cd "$d" && md5 results.csv Figure1.png trace.json energy_old.csv snapshot_backup.hdf5)
out=$("$bin/sph-sod" --n 200 "${quiet[@]}" --out "$d" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "a rerun into a run's folder exited $rc, not 2"
for want in "config.toml" "energy.csv" "summary.json" "checkpoint.hdf5" "3 snapshots (snapshot_0000.hdf5 to snapshot_0002.hdf5)" \
            "would remove exactly these 9 files" "leave the other 5 files there" "Figure1.png" "snapshot_backup.hdf5"; do
  echo "$out" | grep -qF -- "$want" || fail "the refusal does not say '$want': $out"
done
"$bin/sph-sod" --n 104 --t-end 0.01 --dt-out 0.01 "${quiet[@]}" --out "$d" --overwrite > /dev/null 2>&1 \
  || fail "the --overwrite run failed"
[ "$(cd "$d" && md5 results.csv Figure1.png trace.json energy_old.csv snapshot_backup.hdf5)" = "$user_sum" ] \
  || fail "--overwrite changed or removed a user's file: $(ls "$d")"
[ -e "$d/snapshot_0002.hdf5" ] && fail "--overwrite left the old run's snapshot_0002.hdf5"
grep -q '^n=104$' "$d/config.toml" || fail "--overwrite did not write the new config.toml"
grep -qx "snapshot_0000.hdf5" "$d/spmhd-manifest.txt" || fail "the new run's snapshot is not in the manifest"
grep -qx "results.csv" "$d/spmhd-manifest.txt" && fail "the manifest lists a user's file"

# A plot an app writes is the run's: listed, and removed by the next --overwrite.
d="$work/plotted"
"$bin/sph-sod" --n 104 --t-end 0.01 --dt-out 0.01 --quiet --threads 1 --out "$d" > "$work/plot.log" 2>&1
if [ -s "$d/sod.png" ]; then
  grep -qx "sod.png" "$d/spmhd-manifest.txt" || fail "sod.png (the app's plot) is not in the manifest"
  "$bin/sph-sod" --n 104 --t-end 0.01 --dt-out 0.01 "${quiet[@]}" --out "$d" --overwrite > /dev/null 2>&1
  [ -e "$d/sod.png" ] && fail "--overwrite (with --no-plot) left the old run's sod.png"
else
  echo "note: no sod.png (plotting unavailable); the plot-manifest check is skipped"
fi

# A user's file with the name of an output, in a folder no run has used: not replaced.
d="$work/collide"
mkdir -p "$d" && echo "the user's own profiles" > "$d/profiles.csv"
out=$("$bin/sph-sod" --n 104 --t-end 0.01 --dt-out 0.01 "${quiet[@]}" --out "$d" 2>&1); rc=$?
[ $rc -eq 4 ] && echo "$out" | grep -qF "$d/profiles.csv: not written: the file is already there and no run wrote it" \
  || fail "a run into a folder with the user's profiles.csv: rc $rc: $out"
[ "$(cat "$d/profiles.csv")" = "the user's own profiles" ] || fail "the user's profiles.csv was replaced"
grep -q '"status": "io_error"' "$d/summary.json" || fail "summary.json does not record the refused write"

# A run's own input is never removed: --ics and --config inside --out.
d="$work/input"
"$bin/sph-sod" --n 200 --t-end 0.03 --dt-out 0.01 "${quiet[@]}" --out "$d" > /dev/null 2>&1
ics_sum=$(md5 "$d/snapshot_0003.hdf5" "$d/config.toml")
out=$("$bin/sph-run" --ics "$d/snapshot_0003.hdf5" --gamma 1.4 "${quiet[@]}" --out "$d" --overwrite 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -qF "would remove $d/snapshot_0003.hdf5, which this run reads" \
  || fail "sph-run --ics OUT/snapshot_0003.hdf5 --out OUT --overwrite: rc $rc: $out"
out=$("$bin/sph-sod" --config "$d/config.toml" "${quiet[@]}" --out "$d" --overwrite 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -qF "would remove $d/config.toml, which this run reads" \
  || fail "--config OUT/config.toml --out OUT --overwrite: rc $rc: $out"
[ "$(md5 "$d/snapshot_0003.hdf5" "$d/config.toml")" = "$ics_sum" ] || fail "a refused run changed its input"

# ---- moved and copied folders ------------------------------------------------
"$bin/sph-sod" --n 200 "${quiet[@]}" --max-steps 20 --out "$work/straight" > /dev/null 2>&1
"$bin/sph-sod" --n 200 "${quiet[@]}" --max-steps 10 --out "$work/first" > /dev/null 2>&1
mv "$work/first" "$work/moved"
"$bin/sph-sod" --restart "$work/moved/checkpoint.hdf5" --max-steps 20 "${quiet[@]}" > "$work/moved.log" 2>&1 \
  || fail "the restart of a moved folder failed: $(tail -3 "$work/moved.log")"
[ -e "$work/first" ] && fail "the restart of a moved folder recreated the old folder"
why=$("$py" "$compare" "$work/straight/checkpoint.hdf5" "$work/moved/checkpoint.hdf5") \
  || fail "the moved folder's restart differs from the straight run: $why"
cmp -s "$work/straight/energy.csv" "$work/moved/energy.csv" || fail "the moved folder's energy.csv differs"
"$bin/sph-sod" --n 200 "${quiet[@]}" --max-steps 10 --out "$work/original" > /dev/null 2>&1
cp -r "$work/original" "$work/copy"
before=$(md5 "$work/original"/*)
"$bin/sph-sod" --restart "$work/copy/checkpoint.hdf5" --max-steps 20 "${quiet[@]}" > "$work/copy.log" 2>&1 \
  || fail "the restart of a copied folder failed: $(tail -3 "$work/copy.log")"
[ "$(md5 "$work/original"/*)" = "$before" ] || fail "the restart of a copy changed the original folder"
why=$("$py" "$compare" "$work/straight/checkpoint.hdf5" "$work/copy/checkpoint.hdf5") \
  || fail "the copy's restart differs from the straight run: $why"

# ---- configs of other apps, bad --out, a support too large for the box -------
"$bin/sph-gresho" --n 16 --t-end 0.01 "${quiet[@]}" --out "$work/gresho" > /dev/null 2>&1
head -2 "$work/gresho/config.toml" | grep -q '^app="sph-gresho"$' || fail "config.toml does not record its app"
out=$("$bin/sph-sod" --config "$work/gresho/config.toml" "${quiet[@]}" --out "$work/sod-from-gresho" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -qF "was written by sph-gresho, not sph-sod" \
  || fail "sph-sod --config of sph-gresho's config.toml: rc $rc: $out"
[ -e "$work/sod-from-gresho" ] && fail "a refused config created its --out folder"
"$bin/sph-gresho" --config "$work/gresho/config.toml" "${quiet[@]}" --out "$work/gresho-again" > /dev/null 2>&1 \
  || fail "an app refused its own config.toml"
out=$("$bin/sph-sod" --out '' "${quiet[@]}" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -qF -- "--out: the output folder must not be empty" || fail "--out '': rc $rc: $out"
out=$("$bin/sph-sedov" --n 12 --hfact 3 "${quiet[@]}" --out "$work/sedov" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -qF -- "--hfact 3 with --n 12" || fail "sph-sedov --n 12 --hfact 3: rc $rc: $out"
[ -e "$work/sedov" ] && fail "a support too large for the box created its --out folder"

# A turbulence run that ends before 2 T has no steady-state mean: null, not its last value.
"$bin/sph-turbulence" --n 8 --mhd off --t-end 0.5 --dt-out 0.5 "${quiet[@]}" --out "$work/turb" > "$work/turb.log" 2>&1 \
  || fail "the short turbulence run failed: $(tail -3 "$work/turb.log")"
"$py" -c "
import json, sys
d = json.load(open(sys.argv[1]))['diagnostics']
assert d['mach_rms_mean_after_2T'] is None and d['mach_rms_volume_mean_after_2T'] is None, d
" "$work/turb/summary.json" || fail "sph-turbulence ending at 0.5 T reports a mean over t >= 2 T"
grep -q "mean over t >= 2T: none" "$work/turb.log" || fail "sph-turbulence prints a mean over t >= 2T it never reached"

if [ $failures -eq 0 ]; then echo "test_run_folders: all checks passed"; else echo "test_run_folders: $failures failures"; exit 1; fi
