#!/usr/bin/env bash
# Sets up (packages, Release build) and runs the demo: the Orszag-Tang vortex
# at 128^2 with the Tricco & Price resistivity switch (about 1-2 minutes on 2
# cores), then plots density and |B| maps and the magnetic energy.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/bin/sph-orszag-tang --n 128 --resistivity-switch tp13 --out out/orszag-tang --overwrite "$@"
echo "demo: maps in out/orszag-tang/orszag-tang-maps.png, E_mag(t) in out/orszag-tang/orszag-tang-emag.png,"
echo "      numbers in out/orszag-tang/summary.json and energy.csv"
