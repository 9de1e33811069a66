#!/usr/bin/env bash
# Installs what winglbm needs from Debian's archive (when missing) and builds it.
# Usage: scripts/setup.sh [BUILD_DIR]   (default: build). Idempotent: a second run only builds.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}

packages=(build-essential cmake ninja-build pkg-config
          libopenmpi-dev openmpi-bin libhdf5-openmpi-dev libeigen3-dev
          libtoml11-dev libcli11-dev libgtest-dev
          python3 python3-numpy python3-h5py python3-matplotlib python3-skimage
          python3-xarray python3-h5netcdf python3-tqdm paraview python3-paraview xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DWINGLBM_WERROR="${WINGLBM_WERROR:-ON}" -DWINGLBM_NATIVE="${WINGLBM_NATIVE:-ON}" >/dev/null
cmake --build "$build" --parallel "$(nproc)"
echo "setup: built $build/winglbm"
