#!/usr/bin/env bash
# Fuzzes each reader and parser for SECONDS (libFuzzer, AddressSanitizer + UndefinedBehaviorSanitizer) from the
# committed corpus; new inputs go to build-fuzz/corpus/<target>, crashes to build-fuzz/crashes/<target>/.
# Prints each target's executions and findings. Every crash found belongs in tests/fuzz/corpus/<target>/ (the
# corpus replay test then keeps it fixed).
#   validation/fuzz.sh SECONDS [TARGET...]     (targets: scan_reader design_config load_cases)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:?usage: validation/fuzz.sh SECONDS [TARGET...]}"
shift
targets=("$@")
((${#targets[@]})) || targets=(scan_reader design_config load_cases)
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DORTHOCAST_FUZZ=ON \
  -DORTHOCAST_BUILD_TESTS=ON >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/crashes/$t"
  log="build-fuzz/fuzz_$t.log"
  set +e
  "build-fuzz/tests/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=30 \
    -artifact_prefix="build-fuzz/crashes/$t/" "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" >"$log" 2>&1
  status=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  [ -n "$execs" ] || execs=$(grep -o '^Done [0-9]* runs' "$log" | grep -o '[0-9]*' | tail -1 || true)
  # A run stopped by a finding: the last status line's count.
  [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#' || true)
  findings=$(ls "build-fuzz/crashes/$t" | wc -l)
  ran=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o '[0-9]* second' | grep -o '[0-9]*' || true)
  echo "$t: ${ran:-stopped by a finding before} of ${seconds} s, ${execs:-?} executions, corpus $(ls "build-fuzz/corpus/$t" | wc -l) inputs, findings $findings (exit $status; log $log)"
done
