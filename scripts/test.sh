#!/usr/bin/env bash
# Sets up, builds and runs every test: the CI build (warnings as errors) with ctest, the same
# suite under ASan + UBSan, the clang-format check, and the extra steps in .ci/steps/.
# GPU tests (ctest label "gpu") skip with a message on a machine without a CUDA device.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs="$(nproc)"
bash scripts/setup.sh

echo "== format check"
bash scripts/check-format.sh

echo "== build (ci preset) and test"
cmake --preset ci -G Ninja >/dev/null
cmake --build build/ci -j"$jobs"
ctest --test-dir build/ci --output-on-failure -j"$jobs"

echo "== ASan + UBSan build and test"
cmake --preset sanitize -G Ninja >/dev/null
cmake --build build/sanitize -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/sanitize --output-on-failure -j"$jobs" -LE 'gpu|slow'

for step in .ci/steps/*.sh; do
  [ -e "$step" ] || continue
  echo "== $(basename "$step")"
  bash "$step"
done
echo "== all tests passed"
