#!/usr/bin/env bash
# A genuinely full disk (ENOSPC, not the ulimit -f of test_cli.sh): sph-sod
# writes into a 64 KiB tmpfs, mounted in a private user + mount namespace
# (unshare -rm) so that no root is needed. The first snapshot does not fit:
# the run must exit 4 naming it and "No space left on device", leave no
# temporary file, and still write summary.json. Exits 77 (skipped) where the
# namespace or the mount is not allowed.
set -u
app="$1"; work="$2"
if [ "${3:-}" != "--inside" ]; then
  rm -rf "$work"; mkdir -p "$work"
  unshare -rm true 2>/dev/null || { echo "test_disk_full: SKIP: unshare -rm not allowed"; exit 77; }
  exec unshare -rm "$0" "$app" "$work" --inside
fi
mount -t tmpfs -o size=64k tmpfs "$work" 2>/dev/null || { echo "test_disk_full: SKIP: cannot mount a tmpfs"; exit 77; }
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
out=$("$app" --n 800 --t-end 0.02 --dt-out 0.01 --out "$work/run" --no-plot --quiet 2>&1); rc=$?
[ $rc -eq 4 ] || fail "a full disk exited $rc, not 4 (139 is HDF5 crashing at exit): $out"
echo "$out" | grep -qF -- "$work/run/snapshot_0000.hdf5" || fail "the snapshot is not named: $out"
echo "$out" | grep -qi "no space left on device" || fail "the reason is not given: $out"
ls "$work/run" | grep -q '\.tmp\.' && fail "a temporary file was left: $(ls "$work/run")"
grep -q '"status": "io_error"' "$work/run/summary.json" 2>/dev/null || fail "no summary.json with status io_error"
if [ $failures -eq 0 ]; then echo "test_disk_full: all checks passed"; else echo "test_disk_full: $failures failures"; exit 1; fi
