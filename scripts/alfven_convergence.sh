#!/usr/bin/env bash
# Convergence study of the circularly polarised Alfven wave: runs sph-alfven-wave
# at n = 16, 32, 64, 128 (or the sizes given), prints L1 errors and orders, and
# writes OUT/convergence.csv.
#
#   scripts/alfven_convergence.sh [--dim 3] [--kernel quintic] [--sizes "16 32 64"] [--out DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
dim=2; kernel=quintic; sizes="16 32 64 128"; out=out/alfven-convergence; extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dim) dim="$2"; shift 2 ;;
    --kernel) kernel="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) extra+=("$1"); shift ;;
  esac
done
app=build/bin/sph-alfven-wave
[ -x "$app" ] || { echo "alfven_convergence: build first (bash scripts/setup.sh)"; exit 2; }
mkdir -p "$out"
echo "n,l1_B_perp,l1_v_perp,wall_seconds" > "$out/convergence.csv"
for n in $sizes; do
  "$app" --dim "$dim" --kernel "$kernel" --n "$n" --out "$out/n$n" --overwrite --no-snapshots --quiet \
    "${extra[@]}" > "$out/n$n.log"
  /usr/bin/python3 -c "
import json; s = json.load(open('$out/n$n/summary.json'))
print(f\"$n,{s['diagnostics']['l1_B_perp']},{s['diagnostics']['l1_v_perp']},{s['wall_seconds']}\")" >> "$out/convergence.csv"
done
/usr/bin/python3 - "$out/convergence.csv" "$dim" "$kernel" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(f"Alfven wave, {sys.argv[2]}D, {sys.argv[3]} kernel, t = 1 period")
print(f"{'n':>5} {'L1(B_perp)':>12} {'order':>6} {'L1(v_perp)':>12} {'order':>6} {'wall [s]':>9}")
prev = None
for r in rows:
    b, v = float(r["l1_B_perp"]), float(r["l1_v_perp"])
    ob = f"{math.log2(prev[0] / b):6.2f}" if prev else "     -"
    ov = f"{math.log2(prev[1] / v):6.2f}" if prev else "     -"
    print(f"{int(r['n']):5d} {b:12.4e} {ob} {v:12.4e} {ov} {float(r['wall_seconds']):9.2f}")
    prev = (b, v)
PY
