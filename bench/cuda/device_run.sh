#!/usr/bin/env bash
# One call on the GPU machine: (re)use or build the binaries, run the GPU tests, the sanitizers,
# the benchmarks and a short ncu profile; logs go to $OUT (at most 8 files come back).
# Run from the tree's root: bash bench/cuda/device_run.sh [tests|sanitize|bench|ncu|cli ...]
# (no arguments: all). Binaries: prebuilt/ when it runs here, else a fresh `cmake --preset gpu`.
set -uo pipefail
source "$(dirname "$0")/device_env.sh"
stages=${*:-"tests cli bench memcheck racecheck ncu"}

{
  date -u
  nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm --format=csv
  nvcc --version | tail -2
  cmake --version | head -1
} >"$OUT/env_build.log" 2>&1

bin=prebuilt
if ! $bin/volcast_gpu_tests --gtest_list_tests >/dev/null 2>>"$OUT/env_build.log"; then
  log "prebuilt binaries do not run here; building"
  gtest_flag=""
  [ -e /usr/lib/x86_64-linux-gnu/libgtest.a ] || [ -e /usr/lib/libgtest.a ] ||
    gtest_flag="-DVOLCAST_GTEST_SOURCE_DIR=$PWD/googletest"
  cmake --preset gpu -G Ninja $gtest_flag >>"$OUT/env_build.log" 2>&1 &&
    cmake --build build/gpu -j16 >>"$OUT/env_build.log" 2>&1 || { log "build failed"; tail -30 "$OUT/env_build.log"; exit 1; }
  mkdir -p built && cp build/gpu/tests/volcast_gpu_tests build/gpu/bin/bench_cuda_render build/gpu/bin/volcast built/
  bin=built
fi
log "binaries: $bin"

for stage in $stages; do
  case $stage in
    tests)
      log "gpu tests"
      timeout 150 $bin/volcast_gpu_tests 2>&1 >"$OUT/gpu_tests.log"
      log "gpu tests rc=$? $(grep -E '^\[  (PASSED|FAILED) ' "$OUT/gpu_tests.log" | tr '\n' ' ')"
      grep -E '^\[  FAILED  \]' "$OUT/gpu_tests.log" | head -20 | tee -a "$OUT/summary.log"
      ;;
    memcheck | racecheck | initcheck | synccheck)
      # racecheck tracks every shared-memory access: a subset that runs every kernel variant.
      filter=${SANITIZER_FILTER:-*}
      [ $stage = racecheck ] && filter=${RACECHECK_FILTER:-"CudaWorklist.*:CudaBackend.*:CudaParity.SheppLoganU8:CudaParity.TileShapes*"}
      extra=""
      [ $stage = memcheck ] && extra="--leak-check full"
      log "compute-sanitizer $stage ($filter)"
      timeout ${SANITIZER_TIMEOUT:-100} compute-sanitizer --tool $stage $extra --error-exitcode 9 \
        $bin/volcast_gpu_tests --gtest_brief=1 --gtest_filter="$filter" >"$OUT/$stage.log" 2>&1
      rc=$?
      log "$stage rc=$rc: $(grep -E '=+ (ERROR SUMMARY|RACECHECK SUMMARY|LEAK SUMMARY)|PASSED|FAILED' "$OUT/$stage.log" | tail -3 | tr '\n' ' ')"
      ;;
    bench)
      log "bench"
      timeout 150 $bin/bench_cuda_render --json "$OUT/bench.json" >"$OUT/bench.log" 2>&1
      log "bench rc=$?"
      sed -n '/^summary/,$p' "$OUT/bench.log" | tee -a "$OUT/summary.log"
      ;;
    benchquick)
      log "bench (quick: 512^3, 1024^2)"
      timeout 45 $bin/bench_cuda_render --volumes 512 --images 1024 --no-sweeps \
        --json "$OUT/bench.json" >"$OUT/bench.log" 2>&1
      log "bench rc=$?"
      sed -n '/^summary/,$p' "$OUT/bench.log" | tee -a "$OUT/summary.log"
      ;;
    ncu)
      log "ncu"
      timeout 60 ncu --clock-control none --kernel-name regex:renderTilesKernel --launch-count 4 \
        --section SpeedOfLight --section Occupancy --section LaunchStats \
        --section MemoryWorkloadAnalysis --section ComputeWorkloadAnalysis \
        --section WarpStateStats --section SchedulerStats \
        $bin/bench_cuda_render --ncu --frames 1 >"$OUT/ncu.txt" 2>&1
      log "ncu rc=$?"
      ;;
    cli)
      log "cli"
      {
        for b in cuda auto cpu; do
          png=/tmp/render_$b.png
          : # PNGs stay on the machine (8 files come back)
          $bin/volcast render --backend $b --size 512 --demo-size 128 -o $png --stats
          echo "rc=$?"
        done
        $bin/volcast render --backend cuda --ess corners -o /tmp/x.png; echo "ess corners rc=$?"
      } >/tmp/cli.log 2>&1
      tee -a "$OUT/summary.log" </tmp/cli.log
      ;;
  esac
done
log "done"
cat "$OUT/summary.log"
