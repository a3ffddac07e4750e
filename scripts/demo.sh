#!/usr/bin/env bash
# Sets up (packages, Release build) and runs the demo: the Sod shock tube.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/bin/sph-sod --out out/sod "$@"
echo "demo: plot in out/sod/sod.png, numbers in out/sod/summary.json"
