#!/usr/bin/env bash
# No dead work in any app's scene: every field a stage writes is read by
# something, for each app's defaults and every dissipation switch. The audit
# is generated from the effects' declarations (sph-* --describe).
set -u
bindir="$1"
failures=0; runs=0
check() {
  local app="$1"; shift
  local out; out=$("$bindir/$app" --describe --quiet --no-plot --out "$(mktemp -d)" "$@" 2>&1); local rc=$?
  runs=$((runs + 1))
  if [ $rc -ne 0 ] || ! echo "$out" | grep -q "dead work: none"; then
    echo "FAIL: $app $*:"; echo "$out" | grep -E "dead work|error" ; failures=$((failures + 1))
  fi
}
small() { case "$1" in sph-sod|sph-brio-wu) echo "--n 200";; sph-ryu-jones) echo "--n 216";; *) echo "--n 16";; esac; }
for app in sph-sod sph-brio-wu sph-ryu-jones sph-alfven-wave sph-orszag-tang sph-kelvin-helmholtz; do
  n=$(small "$app")
  check "$app" $n
  for v in const mm97 cd10 tp; do check "$app" $n --viscosity-switch "$v"; done
  for c in const price08 tp; do check "$app" $n --conductivity-switch "$c"; done
  check "$app" $n --alpha-u 0
  check "$app" $n --body-force 0.1 0 0
done
for app in sph-brio-wu sph-ryu-jones sph-alfven-wave sph-orszag-tang; do
  n=$(small "$app")
  for r in const pm05 tp13; do check "$app" $n --resistivity-switch "$r"; done
  check "$app" $n --no-cleaning
  check "$app" $n --no-tensile-correction
  check "$app" $n --no-cleaning --resistivity-switch const --viscosity-switch cd10 --conductivity-switch price08
done
check sph-kelvin-helmholtz --n 16 --mhd --bx 0.1
check sph-kelvin-helmholtz --n 16 --mhd --bx 0.1 --resistivity-switch pm05 --no-cleaning
check sph-turbulence --n 8
check sph-turbulence --n 8 --mhd off
for v in const mm97 cd10 tp; do check sph-turbulence --n 8 --viscosity-switch "$v"; done
for r in const pm05 tp13; do check sph-turbulence --n 8 --resistivity-switch "$r"; done
check sph-turbulence --n 8 --no-cleaning
check sph-turbulence --n 8 --clean-subcycles 2 --timesteps global
check sph-orszag-tang --n 16 --clean-subcycles 2
for app in sph-sedov sph-noh; do
  check $app --n 16
  for r in const pm05 tp13; do check $app --n 16 --mhd --resistivity-switch "$r"; done
done
for v in const mm97 cd10 tp; do check sph-gresho --n 16 --viscosity-switch "$v"; done
for r in const pm05 tp13; do check sph-field-loop --n 16 --resistivity-switch "$r"; done
check sph-field-loop --n 16 --no-cleaning
check sph-field-decades --n 8 --no-cleaning
check sph-pairing --n 8
check sph-mhd-blast --n 16
check sph-mhd-blast --n 16 --no-tensile-correction --no-cleaning
check sph-shock-tube --n 40
check sph-dense-sphere --n 8 --contrast 8
check sph-shock-tube --n 40 --dim 2 --mhd --perturbation 0.05
echo "test_dead_work: $runs scenes audited, $failures with dead work"
[ $failures -eq 0 ]
