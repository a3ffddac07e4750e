#!/usr/bin/env bash
# The guard rails of the stability suite, as a user meets them: an MHD run
# whose div B error passes --divb-limit stops with exit 3 and a message that
# names the value and the limit, keeps its last good snapshot and writes no
# later one; the same run under the default limit finishes; and every run's
# summary.json carries its stability record.
set -u
app="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
common=(--n 16 --t-end 0.03 --dt-out 0.01 --quiet --no-plot)

out=$("$app" "${common[@]}" --divb-limit 1e-3 --out "$work/tight" 2>&1); rc=$?
[ $rc -eq 3 ] || fail "--divb-limit 1e-3: exit $rc, want 3: $out"
[[ "$out" == *"div B error ran away"*"--divb-limit 0.001"* ]] || fail "the message does not name the runaway and the limit: $out"
[ -e "$work/tight/snapshot_0000.hdf5" ] || fail "the last good snapshot (t = 0) is missing"
[ -e "$work/tight/snapshot_0001.hdf5" ] && fail "a snapshot after the runaway was written"

"$app" "${common[@]}" --out "$work/default" > "$work/default.log" 2>&1 \
  || fail "the default limit stopped the run: $(tail -3 "$work/default.log")"

/usr/bin/python3 - "$work" <<'PY' || fail "summary.json lacks the stability record"
import json, sys
w = sys.argv[1]
tight = json.load(open(f"{w}/tight/summary.json"))
assert tight["status"] == "unstable" and "--divb-limit" in tight["error"], tight
assert tight["stability"]["divb_error_weighted_max"] > 1e-3, tight["stability"]
ok = json.load(open(f"{w}/default/summary.json"))
s = ok["stability"]
assert ok["status"] == "ok", ok["status"]
for key in ("finite", "h_bisections", "h_reruns", "energy_drift", "divb_error_mean_max",
            "divb_error_max_max", "divb_error_weighted_max", "min_separation"):
    assert key in s, key
assert s["finite"] is True and s["divb_error_weighted_max"] < 1.0, s
assert 0.3 < s["min_separation"]["over_local_spacing"] <= 1.01, s
assert s["energy_drift"] < 1e-3, s
PY
if [ $failures -eq 0 ]; then echo "test_guard_rails: all checks passed"; else echo "test_guard_rails: $failures failures"; exit 1; fi
