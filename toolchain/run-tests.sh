#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: installs the dependencies, then for
# each preset configures, builds and runs its tests.
#   host            unit, sim and vcan (User-Mode Linux) tests; benchmarks built, not run
#   debug-asan      unit tests under AddressSanitizer + UndefinedBehaviorSanitizer
#   aarch64         cross build; unit tests under qemu-aarch64, vcan tests in UML
#   baremetal-check firmware core linked for arm-none-eabi with no heap (+ negative test)
#   fuzz            libFuzzer targets, a bounded number of runs each
# Usage: toolchain/run-tests.sh [PRESET...]   (default: all, in the order above)
set -euo pipefail
cd "$(dirname "$0")/.."
bash toolchain/install-deps.sh

presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(host debug-asan aarch64 baremetal-check fuzz)
jobs=$(nproc)
total_passed=0
total_failed=0
failed_presets=()
suite_start=$(date +%s)
for preset in "${presets[@]}"; do
  start=$(date +%s)
  echo "==== $preset: configure and build"
  cmake --preset "$preset" > "build-$preset.configure.log" 2>&1 || { cat "build-$preset.configure.log"; exit 1; }
  rm -f "build-$preset.configure.log"
  cmake --build --preset "$preset" -j "$jobs"
  echo "==== $preset: test"
  log=$(mktemp)
  set +e
  ctest --preset "$preset" 2>&1 | tee "$log"
  status=${PIPESTATUS[0]}
  set -e
  summary=$(grep -E '[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1 || true)
  if [ -n "$summary" ]; then
    all=$(echo "$summary" | sed -E 's/.* out of ([0-9]+).*/\1/')
    failed=$(echo "$summary" | sed -E 's/.* ([0-9]+) tests? failed.*/\1/')
    total_passed=$((total_passed + all - failed))
    total_failed=$((total_failed + failed))
  elif [ "$status" -ne 0 ]; then
    total_failed=$((total_failed + 1))
  fi
  rm -f "$log"
  [ "$status" -eq 0 ] || failed_presets+=("$preset")
  echo "==== $preset: done in $(( $(date +%s) - start )) s"
done
echo "==== suite time $(( $(date +%s) - suite_start )) s"
if [ ${#failed_presets[@]} -gt 0 ]; then
  echo "failed presets: ${failed_presets[*]}"
fi
echo "tests: $total_passed passed, $total_failed failed"
[ ${#failed_presets[@]} -eq 0 ]
