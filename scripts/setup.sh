#!/usr/bin/env bash
# Installs what the project needs from Debian's packages (idempotent), then
# configures and builds the Release tree in build/.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake g++ libtbb-dev libeigen3-dev libhdf5-dev libnanoflann-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
          python3-matplotlib python3-h5py python3-numpy python3-yt)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
