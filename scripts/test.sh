#!/usr/bin/env bash
# Sets up, builds and runs every test (what CI runs through .ci/run):
#   1. the clang-format check,
#   2. the CI build (Release, warnings as errors, CUDA when nvcc is found) and its ctest suite,
#   3. the same CPU suite built with ASan + UBSan,
#   4. every extra step in .ci/steps/*.sh (other parts of the project drop theirs there).
# GPU tests (ctest label "gpu") skip with a message on a machine without a CUDA device.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs="$(nproc)"
start=$SECONDS
stage() {
  echo "== $1 ($((SECONDS - start)) s so far)"
}
configure() {  # configure quietly; show the log when it fails
  local log="build/$1-configure.log"
  mkdir -p build
  if ! cmake --preset "$1" -G Ninja >"$log" 2>&1; then
    cat "$log" >&2
    echo "test: configuring preset $1 failed" >&2
    exit 1
  fi
  grep -E "^-- volcast" "$log" || true
}

bash scripts/setup.sh

stage "format check"
bash scripts/check-format.sh

stage "build (ci preset: -Werror) and test"
configure ci
cmake --build build/ci -j"$jobs"
ctest --test-dir build/ci --output-on-failure -j"$jobs" -LE mpi  # mpi: .ci/steps/mpi.sh

stage "ASan + UBSan build and test"
configure sanitize
cmake --build build/sanitize -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/sanitize --output-on-failure -j"$jobs" -LE 'gpu|slow|mpi'

for step in .ci/steps/*.sh; do
  [ -e "$step" ] || continue
  stage "$(basename "$step")"
  bash "$step"
done
echo "== all tests passed in $((SECONDS - start)) s"
