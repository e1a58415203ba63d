#!/usr/bin/env bash
# Sets up frdp on a fresh Debian machine: installs the Debian packages it needs (when
# missing), configures and builds in ./build (Release). Idempotent; safe to rerun.
#   FRDP_BUILD_DIR   build directory (default: build)
#   FRDP_BUILD_TYPE  CMake build type (default: Release)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FRDP_BUILD_DIR:-$here/build}
type=${FRDP_BUILD_TYPE:-Release}

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libsuitesparse-dev libsundials-dev libcgal-dev libgmp-dev libmpfr-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libmuparser-dev
  libgtest-dev libbenchmark-dev librsvg2-bin python3-numpy python3-scipy time
  pybind11-dev python3-pybind11 python3-pytest python3-dev
  libopenmpi-dev openmpi-bin
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "frdp setup: installing ${missing[*]}" >&2
  sudo=""; [ "$(id -u)" = 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE="$type" >/dev/null
cmake --build "$build" -j"$(nproc)"
