#!/usr/bin/env bash
# One call on the GPU machine for issue 6: build, the streaming tests, `volcast bench`.
# Run from the tree's root there: bash bench/device_stream_run.sh [bench seconds]
# Expects data/*.nii.gz (NIfTI-1, u8, vox_offset 352) and googletest/ beside the sources; writes
# its logs and results to $OUT (at most 8 files come back). Warnings are not errors there: its
# gcc 13 warns differently from the gcc 12 that CI (-DVOLCAST_WERROR=ON) builds with.
set -u
OUT=${OUT:-/tmp/out}
BENCH_SECONDS=${1:-200}
mkdir -p "$OUT"
{
  date -u +%FT%TZ
  nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv
  nproc
  nvcc --version | tail -1
} >"$OUT/env.txt" 2>&1

# Datasets: gunzip into raw files the bench reads with a 352-byte header skip.
mkdir -p /tmp/data
manifest=/tmp/data/manifest.txt
: >"$manifest"
add() {  # name file X Y Z sx sy sz tf
  [ -f "data/$2.nii.gz" ] || return 0
  gunzip -c "data/$2.nii.gz" >"/tmp/data/$2.nii"
  echo "$1 /tmp/data/$2.nii $3 $4 $5 u8 352 $6 $7 $8 $9" >>"$manifest"
}
add bonsai bonsai 256 256 256 1 1 1 ct-soft-bone
add engine engine 256 256 128 1 1 1 ct-bone
add AVM AVM 337 319 154 0.5469 0.5469 1.0 ct-bone
add carp carp 256 512 256 1 1 1 ct-soft-bone
add heptane heptane 302 302 302 1 1 1 cool-warm
cat "$manifest" >>"$OUT/env.txt"

gtest=()
[ -d googletest ] && gtest=(-DVOLCAST_GTEST_SOURCE_DIR="$PWD/googletest")
t0=$(date +%s)
{
  cmake --preset gpu -G Ninja "${gtest[@]}" &&
    cmake --build build/gpu -j16 --target volcast_cli volcast_gpu_tests
} >"$OUT/build.log" 2>&1
build_rc=$?
echo "build rc=$build_rc in $(( $(date +%s) - t0 )) s" | tee -a "$OUT/build.log"
if [ $build_rc -ne 0 ]; then
  tail -60 "$OUT/build.log"
  exit 1
fi

t0=$(date +%s)
timeout 150 ./build/gpu/tests/volcast_gpu_tests --gtest_filter='StreamPipeline.*:CudaBackend.*' \
  >"$OUT/gpu_tests.log" 2>&1
echo "stream + backend gpu tests rc=$? in $(( $(date +%s) - t0 )) s" | tee -a "$OUT/gpu_tests.log"
grep -E "^\[  (FAILED|PASSED|SKIPPED) |Failure|512x384" "$OUT/gpu_tests.log" | head -40

t0=$(date +%s)
timeout $((BENCH_SECONDS + 60)) ./build/gpu/bin/volcast bench --out "$OUT" --datasets "$manifest" \
  --time-limit "$BENCH_SECONDS" --frames "${FRAMES:-8}" --warmup 1 --cpu-frames 2 \
  >"$OUT/bench_stdout.log" 2>&1
echo "bench rc=$? in $(( $(date +%s) - t0 )) s"
tail -c 5000 "$OUT/bench_stdout.log"
