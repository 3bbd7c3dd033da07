#!/usr/bin/env bash
# One call on the GPU machine for everything the GPU issues need, from binaries built on the
# workstation (the ci preset builds the CUDA backend for sm_90 + PTX): GPU tests, compute-sanitizer
# memcheck and racecheck, bench_cuda_render, `volcast bench`, bench_cuda_ooc and the web viewer's
# latency with the CUDA backend, then an ncu profile of the render kernel. Steps run in order of
# importance, each writing to $OUT as it goes, so a call cut short by the device budget still
# returns what finished.
# Prepare on the workstation with bench/device_all_prep.sh; there: bash bench/device_all_run.sh
set -u
OUT=${OUT:-/tmp/out}
R=$PWD/.devtree/run
mkdir -p "$OUT" /tmp/vc
t0=$(date +%s)
log() { echo "== [$(( $(date +%s) - t0 ))s] $*" | tee -a "$OUT/summary.log"; }

tar -C /tmp/vc -xJf "$R/pack.tar.xz" || { log "unpack failed"; exit 1; }
B=/tmp/vc/bin
export LD_LIBRARY_PATH=/tmp/vc/lib:/usr/local/cuda/lib64
export PATH=/usr/local/cuda/bin:$PATH
export VOLCAST_DATA_DIR=$R/data
{
  date -u +%FT%TZ
  nvidia-smi --query-gpu=name,driver_version,memory.total,memory.free,clocks.max.sm --format=csv
  nproc
  free -g | head -2
  df -h /tmp | tail -1
} >"$OUT/env.log" 2>&1
cat "$OUT/env.log" >>"$OUT/summary.log"

# 1. correctness: the whole GPU suite, and the sanitizers on subsets that run every kernel variant,
#    side by side (none of them is timed).
log "gpu tests + memcheck + racecheck"
MEM="CudaBackend.*:CudaWorklist.*:CudaParity.SheppLoganU8:CudaParity.CarotidF32BigEndian:StreamPipeline.*:OocGpu.ALinearRamp*:OocGpu.AMovingCamera*:OocGpu.TooSmall*"
RACE="CudaWorklist.*:CudaParity.SheppLoganU8:CudaParity.TileShapes*:StreamPipeline.GpuStageOne*:OocGpu.ALinearRamp*"
(cd /tmp && timeout 55 stdbuf -oL -eL $B/volcast_gpu_tests >"$OUT/gpu_tests.log" 2>&1; echo "rc=$?" >>"$OUT/gpu_tests.log") &
(cd /tmp && timeout 55 compute-sanitizer --tool memcheck --leak-check full --error-exitcode 9 \
  $B/volcast_gpu_tests --gtest_brief=1 --gtest_filter="$MEM" >"$OUT/memcheck.log" 2>&1
  echo "rc=$?" >>"$OUT/memcheck.log") &
(cd /tmp && timeout 55 compute-sanitizer --tool racecheck --error-exitcode 9 \
  $B/volcast_gpu_tests --gtest_brief=1 --gtest_filter="$RACE" >"$OUT/racecheck.log" 2>&1
  echo "rc=$?" >>"$OUT/racecheck.log") &
wait
grep -E "^\[  (PASSED|FAILED) |^\[  FAILED|tests ran|^rc=" "$OUT/gpu_tests.log" | tee -a "$OUT/summary.log"
for t in memcheck racecheck; do
  echo "$t: $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY|LEAK SUMMARY|PASSED|FAILED|^rc=' "$OUT/$t.log" | tr '\n' ' ')" |
    tee -a "$OUT/summary.log"
done

# 2. issue 5: the renderer's benchmark (256^3, 512^3, 1024^3 x 512^2..2048^2, shaded/unshaded, steps).
log "bench_cuda_render"
(cd /tmp && timeout 45 stdbuf -oL -eL $B/bench_cuda_render --frames 50 --json "$OUT/bench_cuda_render.json" \
  >"$OUT/bench_cuda_render.log" 2>&1; echo "rc=$?" >>"$OUT/bench_cuda_render.log")
tail -3 "$OUT/bench_cuda_render.log" | tee -a "$OUT/summary.log"

# 3. issue 6: `volcast bench` on the real datasets and procedural sweeps.
log "volcast bench"
mkdir -p /tmp/data
: >/tmp/data/manifest.txt
add() { # name file X Y Z sx sy sz tf
  [ -f "$2" ] || return 0
  gunzip -c "$2" >"/tmp/data/$1.nii"
  echo "$1 /tmp/data/$1.nii $3 $4 $5 u8 352 $6 $7 $8 $9" >>/tmp/data/manifest.txt
}
S=$R/data/VolumeRenderingData/OpenSciVis
add bonsai $S/bonsai.nii.gz 256 256 256 1 1 1 ct-soft-bone
add engine $S/engine.nii.gz 256 256 128 1 1 1 ct-bone
add AVM $R/sdata/AVM.nii.gz 337 319 154 0.5469 0.5469 1.0 ct-bone
add carp $R/sdata/carp.nii.gz 256 512 256 1 1 1 ct-soft-bone
add heptane $S/heptane.nii.gz 302 302 302 1 1 1 cool-warm
mkdir -p "$OUT/stream"
(cd /tmp && timeout 60 stdbuf -oL -eL $B/volcast bench --out "$OUT/stream" --datasets /tmp/data/manifest.txt \
  --time-limit 40 --frames 8 --warmup 1 --cpu-frames 2 >"$OUT/stream/stdout.log" 2>&1
  echo "rc=$?" >>"$OUT/stream/stdout.log")
tail -3 "$OUT/stream/stdout.log" | tee -a "$OUT/summary.log"

# 4. issue 7: in-core vs bricked, upload bandwidth, a large on-disk volume.
log "bench_cuda_ooc"
(cd /tmp && timeout 45 stdbuf -oL -eL $B/bench_cuda_ooc --frames 10 --warmup 2 --large-gib 4 --large-budget-gib 1 \
  --large-path /tmp/large.raw --json "$OUT/bench_cuda_ooc.json" >"$OUT/bench_cuda_ooc.log" 2>&1
  echo "rc=$?" >>"$OUT/bench_cuda_ooc.log")
tail -3 "$OUT/bench_cuda_ooc.log" | tee -a "$OUT/summary.log"
rm -f /tmp/large.raw

# 5. issue 8: input-to-frame latency of `volcast serve --backend cuda` (scripted WebSocket client).
log "web latency (cuda)"
(
  cd /tmp
  $B/volcast serve --port 0 --quiet --max-side 2048 --backend cuda --demo-size 256 >/tmp/serve.log 2>&1 &
  pid=$!
  port=""
  for _ in $(seq 50); do
    port=$(grep -o 'http://[0-9.]*:[0-9]*' /tmp/serve.log | head -1 | sed 's/.*://')
    [ -n "$port" ] && break
    sleep 0.2
  done
  head -3 /tmp/serve.log
  for c in 1 8; do
    echo "== 512x512, $c client(s)"
    timeout 12 $B/volcast_ws_client --port "$port" --clients $c --frames 100 --final-every 20 \
      --size 512x512 --timeout-s 10 --json "$OUT/latency-512-c$c.json"
  done
  kill $pid
) >"$OUT/latency.log" 2>&1
tail -12 "$OUT/latency.log" >>"$OUT/summary.log"
# 6. issue 5: what limits the kernel (ncu works there with --clock-control none).
log "ncu"
(cd /tmp && timeout 40 ncu --clock-control none --kernel-name regex:renderTilesKernel --launch-count 4 \
  --section SpeedOfLight --section Occupancy --section LaunchStats --section MemoryWorkloadAnalysis \
  --section WarpStateStats --section SchedulerStats \
  $B/bench_cuda_render --ncu --frames 1 >"$OUT/ncu.txt" 2>&1; echo "rc=$?" >>"$OUT/ncu.txt")
tail -2 "$OUT/ncu.txt" | tee -a "$OUT/summary.log"
log "done"
