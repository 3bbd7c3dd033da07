#!/usr/bin/env bash
# One call on the GPU machine for issue 7 (volumes larger than GPU memory): build, the out-of-core
# GPU tests, a CLI check of --gpu-memory-budget, and bench_cuda_ooc; logs to $OUT, a short summary
# last. Prepare the tree first with bench/cuda/ooc_device_prep.sh (on the workstation).
# From the tree's root: bash bench/cuda/ooc_device_run.sh [build tests cli bench] (default: all)
# Environment: OOC_LARGE_GIB (size of the large on-disk volume; default: what disk and RAM allow,
# at most 32), OOC_BENCH_ARGS (extra bench_cuda_ooc arguments).
set -uo pipefail
source "$(dirname "$0")/device_env.sh"
stages=${*:-"build tests cli bench"}
t_start=$(date +%s)
elapsed() { echo "$(( $(date +%s) - t_start ))s"; }
# The device tool allows 600 s per call: every stage gets at most what is left of ~580 s.
left() { local l=$(( 580 - ($(date +%s) - t_start) )); [ "$l" -gt "$1" ] && l=$1; [ "$l" -lt 5 ] && l=5; echo "$l"; }

{
  date -u
  nvidia-smi --query-gpu=name,driver_version,memory.total,memory.free,clocks.max.sm --format=csv
  nvcc --version | tail -2
  cmake --version | head -1
  nproc
  free -g
  df -h "$PWD" /tmp
  git -C "$PWD" log --oneline -1 2>/dev/null || true
} >"$OUT/env.log" 2>&1

bin=build/gpu
for stage in $stages; do
  case $stage in
    build)
      log "build ($(elapsed))"
      gtest_flag=""
      [ -e /usr/lib/x86_64-linux-gnu/libgtest.a ] || [ -e /usr/lib/libgtest.a ] ||
        gtest_flag="-DVOLCAST_GTEST_SOURCE_DIR=$PWD/googletest"
      if cmake --preset gpu -G Ninja $gtest_flag >"$OUT/build.log" 2>&1 &&
        timeout $(left 330) cmake --build build/gpu -j"$(nproc)" --target volcast_gpu_tests bench_cuda_ooc \
          volcast_cli >>"$OUT/build.log" 2>&1; then
        log "build ok ($(elapsed))"
      else
        log "build FAILED ($(elapsed))"
        grep -E "error|Error" "$OUT/build.log" | head -30 | tee -a "$OUT/summary.log"
        exit 1
      fi
      ;;
    tests)
      log "ooc gpu tests ($(elapsed))"
      timeout $(left 200) $bin/tests/volcast_gpu_tests --gtest_filter='Ooc*' >"$OUT/ooc_gpu_tests.log" 2>&1
      rc=$?
      log "ooc gpu tests rc=$rc: $(grep -cE '^\[       OK \]' "$OUT/ooc_gpu_tests.log") ok, $(grep -cE '^\[  FAILED  \].*ms\)$' "$OUT/ooc_gpu_tests.log") failed, $(grep -cE '^\[  SKIPPED \].*ms\)$' "$OUT/ooc_gpu_tests.log") skipped ($(elapsed))"
      grep -E '^\[  FAILED  \]|Failure|rror' "$OUT/ooc_gpu_tests.log" | head -30 | tee -a "$OUT/summary.log"
      # The worst strict and texture differences seen, for the note.
      grep '^OOC strict' "$OUT/ooc_gpu_tests.log" | sort -g -k4 | tail -2 | tee -a "$OUT/summary.log"
      grep '^OOC texture' "$OUT/ooc_gpu_tests.log" | sort -g -k4 | head -2 | tee -a "$OUT/summary.log"
      grep '^OOC ramp' "$OUT/ooc_gpu_tests.log" | tee -a "$OUT/summary.log"
      # Not broken: the in-core GPU tests (quick subset).
      timeout $(left 60) $bin/tests/volcast_gpu_tests --gtest_filter='CudaBackend.*:CudaParity.SheppLoganU8' \
        >"$OUT/incore_gpu_tests.log" 2>&1
      log "in-core gpu tests rc=$?: $(grep -cE '^\[       OK \]' "$OUT/incore_gpu_tests.log") ok, $(grep -cE '^\[  FAILED  \].*ms\)$' "$OUT/incore_gpu_tests.log") failed"
      ;;
    cli)
      log "cli ($(elapsed))"
      {
        $bin/bin/volcast render --backend cuda --ess none --demo-size 256 --size 512 \
          --gpu-memory-budget 4M --stats -o /tmp/ooc_bricked.png
        echo "rc=$?"
        $bin/bin/volcast render --backend cuda --ess none --demo-size 256 --size 512 \
          --stats -o /tmp/ooc_incore.png
        echo "rc=$?"
        $bin/bin/volcast render --backend cuda --ess none --demo-size 64 --size 64 \
          --gpu-memory-budget 20k -o /tmp/ooc_tiny.png
        echo "rc=$? (expected 3: the budget cannot hold one brick)"
      } >"$OUT/cli.log" 2>&1
      tee -a "$OUT/summary.log" <"$OUT/cli.log"
      ;;
    bench)
      avail=$(df --output=avail -B1 /tmp | tail -1)
      ram=$(awk '/MemTotal/ {print $2 * 1024}' /proc/meminfo)
      large=${OOC_LARGE_GIB:-$(awk -v a="$avail" -v r="$ram" 'BEGIN {
        g = a * 0.7 / 2^30; m = r * 0.45 / 2^30; if (m < g) g = m; if (g > 32) g = 32;
        printf "%d", (g < 1 ? 0 : g) }')}
      log "bench (large volume ${large} GiB; $(elapsed))"
      largeArgs="--large-gib $large"
      [ "$large" -ge 1 ] || largeArgs="--no-large"
      if [ "$(left 1000)" -lt 200 ]; then
        largeArgs="--no-large"
        log "less than 200 s left: the large on-disk volume is skipped (run: bash $0 bench)"
      fi
      timeout $(left 400) $bin/bin/bench_cuda_ooc --json "$OUT/ooc_bench.json" $largeArgs \
        ${OOC_BENCH_ARGS:-} >"$OUT/ooc_bench.log" 2>&1
      log "bench rc=$? ($(elapsed))"
      tee -a "$OUT/summary.log" <"$OUT/ooc_bench.log"
      rm -f /tmp/volcast_ooc_large.raw
      ;;
  esac
done
log "done ($(elapsed))"
cat "$OUT/summary.log"
