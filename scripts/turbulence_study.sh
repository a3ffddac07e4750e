#!/usr/bin/env bash
# The dynamo study (issue 11): Mach 10 driven turbulence with a 1e-10 seed
# field, one run per resistivity switch (const alpha_B = 1, pm05, tp13), then
# the column-integrated B_x maps at 2 T side by side and a table of Mach
# number, growth rate, div B error and cost. Runs resume from their
# checkpoints (written every 10 wall-clock minutes): rerun with a larger
# --t-end to extend them. --clean-subcycles N runs with N cleaning subcycles
# per step, in folders of their own (n32-tp13-sub16).
#
#   scripts/turbulence_study.sh --n 32 --t-end 10 --threads 2 --out out/turbulence-study
#   scripts/turbulence_study.sh --n 32 --t-end 20 --switches tp13 --clean-subcycles 16
set -euo pipefail
n=32; t_end=10; threads=0; out=out/turbulence-study; switches="const pm05 tp13"; subcycles=0
while [ $# -gt 0 ]; do
  case "$1" in
    --n) n="$2"; shift 2;;
    --t-end) t_end="$2"; shift 2;;
    --threads) threads="$2"; shift 2;;
    --out) out="$2"; shift 2;;
    --switches) switches="$2"; shift 2;;
    --clean-subcycles) subcycles="$2"; shift 2;;
    -h|--help) sed -n 2,11p "$0"; exit 0;;
    *) echo "turbulence_study.sh: unknown option $1 (see --help)" >&2; exit 2;;
  esac
done
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin/sph-turbulence"
py=/usr/bin/python3
dirs=()
for sw in $switches; do
  d="$out/n$n-$sw"
  flags=(--n "$n" --resistivity-switch "$sw" --threads "$threads" --checkpoint-every 10)
  if [ "$subcycles" != 0 ]; then d="$d-sub$subcycles"; flags+=(--clean-subcycles "$subcycles" --timesteps global); fi
  dirs+=("$d")
  [ "$sw" = const ] && flags+=(--alpha-b 1)
  reached=0
  if [ -f "$d/summary.json" ] && [ -f "$d/energy.csv" ]; then
    # t / T of the last energy.csv row against --t-end: a finished run is left
    # as it is (a zero-length restart would replace its summary).
    reached=$("$py" -c "import csv, json, sys
T = json.load(open(sys.argv[1]))['diagnostics']['turnover_time']
rows = list(csv.DictReader(open(sys.argv[2])))
print(1 if rows and float(rows[-1]['time']) >= float(sys.argv[3]) * T * (1 - 1e-9) else 0)" \
      "$d/summary.json" "$d/energy.csv" "$t_end")
  fi
  if [ "$reached" = 1 ]; then
    echo "== $sw: $d has reached $t_end T already"
  elif [ -f "$d/checkpoint.hdf5" ]; then
    echo "== $sw: continuing $d to $t_end T"
    "$bin" --restart "$d/checkpoint.hdf5" --t-end "$t_end" --threads "$threads" --out "$d" \
      --checkpoint-every 10
  else
    echo "== $sw: new run in $d to $t_end T"
    "$bin" "${flags[@]}" --t-end "$t_end" --out "$d"
  fi
done
turnover=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['diagnostics']['turnover_time'])" "${dirs[0]}/summary.json")
# Runs with subcycles get outputs of their own, so that they do not replace
# the plain runs' maps and table.
suffix=""; [ "$subcycles" != 0 ] && suffix="-sub$subcycles"
maps="$out/turbulence_bx_maps_n$n$suffix.png"
"$py" "$root/scripts/plot_turbulence.py" --compare "${dirs[@]}" --labels $switches \
  --time "$("$py" -c "print(2 * $turnover)")" --output "$maps"
"$py" "$root/scripts/turbulence_table.py" "${dirs[@]}" | tee "$out/turbulence_table_n$n$suffix.md"
echo "maps: $maps"
