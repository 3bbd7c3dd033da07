#!/usr/bin/env bash
# Data-parallel rendering (issue 15): `mpirun --oversubscribe -np N volcast render` on the CPU
# backend for N = 1, 2, 3, 4, 8 against the single-process image, every mode, cameras outside and
# inside the volume, real and random volumes, and the faults (tests/mpi, ctest label mpi). Uses
# the CI build tree; skipped with a message when that build has no MPI support.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
build="${VOLCAST_MPI_BUILD:-build/ci}"
[ -f "$build/CMakeCache.txt" ] || cmake --preset ci -G Ninja >/dev/null
if ! grep -q "^VOLCAST_MPIEXEC:FILEPATH=/" "$build/CMakeCache.txt"; then
  echo "mpi: skipped: $build was configured without MPI rendering (bash scripts/setup.sh)"
  exit 0
fi
cmake --build "$build" -j"$(nproc)" --target volcast_cli volcast_mpi_tests
# Open MPI runs as root only when told; CI containers often are root.
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
start=$SECONDS
ctest --test-dir "$build" -L mpi --output-on-failure
echo "mpi: passed in $((SECONDS - start)) s"
