#!/usr/bin/env bash
# --nu, --zeta and --eta as a user runs them: on the apps where a user sets the
# Reynolds numbers they reach the scene (the stage table and the snapshot's
# HydroScheme name the effects); elsewhere, and --eta without a magnetic
# field, they are refused with a message naming the flag.
set -u
bin="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
expect_error() { # want app args...
  local want="$1" app="$2"; shift 2
  local out; out=$("$bin/$app" "$@" --out "$work/bad" 2>&1); local rc=$?
  [ $rc -ne 0 ] || fail "'$app $*' exited 0"
  echo "$out" | grep -qi -- "$want" || fail "'$app $*' did not mention '$want': $out"
}
for app in sph-orszag-tang sph-alfven-wave sph-kelvin-helmholtz sph-turbulence sph-run; do
  "$bin/$app" --help | grep -q -- "--eta" || fail "$app --help does not list --eta"
done
expect_error "--nu" sph-sod --nu 1e-3
expect_error "--eta" sph-brio-wu --eta 1e-3
expect_error "--nu" sph-orszag-tang --nu -1
expect_error "--eta 1e-3 has no effect without a magnetic field" sph-kelvin-helmholtz --eta 1e-3
expect_error "--eta 1e-3 has no effect without a magnetic field" sph-turbulence --mhd off --eta 1e-3
expect_error "--diffusion-factor" sph-orszag-tang --diffusion-factor 2

"$bin/sph-orszag-tang" --n 16 --describe --nu 1e-3 --zeta 1e-3 --eta 1e-3 > "$work/describe.txt" 2>&1 \
  || fail "--describe failed: $(cat "$work/describe.txt")"
for stage in "physical viscosity (physical viscosity)" "Ohmic resistivity (Ohmic resistivity)" \
             "viscous diffusion timestep" "Ohmic diffusion timestep" "Ohmic relaxation timestep"; do
  grep -q "$stage" "$work/describe.txt" || fail "--describe does not list '$stage'"
done
"$bin/sph-orszag-tang" --describe --n 16 > "$work/plain.txt" 2>&1
grep -q "physical viscosity\|Ohmic" "$work/plain.txt" && fail "a run without --nu/--eta has the effects"

"$bin/sph-orszag-tang" --n 32 --t-end 0.02 --dt-out 0.01 --nu 1e-3 --eta 2e-3 --no-plot --quiet \
  --out "$work/ot" > "$work/ot.log" 2>&1 || fail "sph-orszag-tang --nu --eta failed: $(cat "$work/ot.log")"
/usr/bin/python3 - "$work/ot" <<'PY' || fail "the snapshot does not record the physical dissipation"
import sys
import h5py
with h5py.File(f"{sys.argv[1]}/snapshot_0002.hdf5") as f:
    s = f["HydroScheme"].attrs
    assert float(s["Physical viscosity nu"]) == 1e-3, dict(s)
    assert float(s["Ohmic resistivity eta"]) == 2e-3, dict(s)
PY
[ $failures -eq 0 ] && echo "all dissipation CLI checks passed"
exit $failures
