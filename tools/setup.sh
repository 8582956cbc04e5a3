#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs the Debian packages orthocast needs, builds it
# (Release, ccache), then either designs the bundled sample scan (demo) or runs the whole test suite (test).
#   tools/setup.sh demo   ->  out/demo/cast.stl, out/demo/design.json
#   tools/setup.sh test   ->  ctest over every unit test
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-test}"

packages=(build-essential cmake ccache pkg-config
          libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libtet1.5-dev libnlopt-cxx-dev
          libgtest-dev nlohmann-json3-dev libcli11-dev libsuitesparse-dev libopenblas-dev)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"

case "$mode" in
  demo)
    ./build/tools/orthocast design tools/examples/forearm_hand_scan.stl --config tools/examples/forearm.json \
      -o out/demo --keep-stages
    echo "demo: cast in out/demo/cast.stl, report in out/demo/design.json (all lengths mm, mass g)"
    ;;
  test)
    ctest --test-dir build --output-on-failure -j"$jobs"
    ;;
  *)
    echo "usage: tools/setup.sh demo|test" >&2
    exit 1
    ;;
esac
