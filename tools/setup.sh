#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs the Debian packages orthocast needs, builds it
# (Release, ccache), then either optimizes the bundled sample scan (demo) or runs the whole test suite (test).
#   tools/setup.sh demo   ->  out/demo/report.html (the bundled scan optimized against the clinical load set),
#                             out/demo/best/cast.stl
#   tools/setup.sh test   ->  ctest over every unit test, then the FE tests again under AddressSanitizer +
#                             UndefinedBehaviorSanitizer
#   tools/setup.sh sanitize ->  every unit test under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-test}"

packages=(build-essential cmake ccache pkg-config
          libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libtet1.5-dev libnlopt-cxx-dev
          libgtest-dev nlohmann-json3-dev libcli11-dev libsuitesparse-dev libopenblas-dev
          libfmt-dev libmd4c-dev libmd4c-html0-dev libpetsc-real3.18-dev libssl-dev)
[ "$mode" = demo ] && packages+=(f3d xvfb xauth)  # the report's stress pictures
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs="$(nproc 2>/dev/null || echo 2)"
export CCACHE_BASEDIR="$PWD"  # paths relative to the checkout: a fresh clone elsewhere still hits the cache
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"

case "$mode" in
  demo)
    ./build/tools/orthocast optimize tools/examples/forearm_hand_scan.stl --config tools/examples/forearm_clinical.json \
      -o out/demo
    echo "demo: report in out/demo/report.html, lightest safe cast in out/demo/best/cast.stl (lengths mm, mass g)"
    ;;
  test)
    ctest --test-dir build --output-on-failure -j"$jobs"
    # The FE suite again under AddressSanitizer + UndefinedBehaviorSanitizer (fem/ builds without CGAL, so this
    # fits the CI budget; `tools/setup.sh sanitize` runs every suite sanitized, ~30 min cold on 2 cores).
    cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DORTHOCAST_SANITIZE=ON >/dev/null
    cmake --build build-asan -j"$jobs" --target fem_tests
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 build-asan/tests/fem_tests \
      --gtest_brief=1 --gtest_filter=-IterativeSolver.*:PetscSession.*
    # The tests that start PETSc without the leak check: OpenMPI keeps allocations from its initialization
    # (in plugins it has unloaded by exit), which LeakSanitizer reports; every other check stays on.
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 build-asan/tests/fem_tests \
      --gtest_brief=1 --gtest_filter=IterativeSolver.*:PetscSession.*
    ;;
  sanitize)
    cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DORTHOCAST_SANITIZE=ON >/dev/null
    cmake --build build-asan -j"$jobs"
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir build-asan --output-on-failure -j"$jobs"
    ;;
  *)
    echo "usage: tools/setup.sh demo|test|sanitize" >&2
    exit 1
    ;;
esac
