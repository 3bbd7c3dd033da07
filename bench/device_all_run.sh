#!/usr/bin/env bash
# One call on the GPU machine for everything the GPU issues need, from binaries built on the
# workstation (the ci preset builds the CUDA backend for sm_90 + PTX): GPU tests, compute-sanitizer
# memcheck and racecheck, bench_cuda_render, `volcast bench`, bench_cuda_ooc and the web viewer's
# latency with the CUDA backend, then an ncu profile of the render kernel. Steps run in order of
# importance, each writing to $OUT as it goes, so a call cut short by the device budget still
# returns what finished.
# Prepare on the workstation with bench/device_all_prep.sh; there: bash bench/device_all_run.sh
# Only 8 files come back from the device tool: every result goes under $RES, and after each step
# $RES is packed into the one tarball $OUT/results.tar.gz (written to a temporary name, then
# renamed, so a call cut short returns the last complete pack).
set -u
OUT=${OUT:-/tmp/out}
RES=/tmp/res
R=$PWD/.devtree/run
mkdir -p "$OUT" "$RES" /tmp/vc
t0=$(date +%s)
log() { echo "== [$(( $(date +%s) - t0 ))s] $*" | tee -a "$RES/summary.log"; }
pack() {
  tar -C "$RES" -czf "$OUT/results.tar.gz.part" . && mv "$OUT/results.tar.gz.part" "$OUT/results.tar.gz"
  cp "$RES/summary.log" "$OUT/summary.log"
}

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
  command -v compute-sanitizer ncu nsys
} >"$RES/env.log" 2>&1
cat "$RES/env.log" >>"$RES/summary.log"

# 1. correctness: the whole GPU suite, and the sanitizers on subsets that run every kernel variant,
#    side by side (none of them is timed).
pack
log "gpu tests + memcheck + racecheck"
MEM="CudaBackend.*:CudaWorklist.*:CudaParity.SheppLoganU8:CudaParity.CarotidF32BigEndian:StreamPipeline.*:OocGpu.ALinearRamp*:OocGpu.AMovingCamera*:OocGpu.TooSmall*"
RACE="CudaWorklist.*:CudaParity.SheppLoganU8:CudaParity.TileShapes*:StreamPipeline.GpuStageOne*:OocGpu.ALinearRamp*"
(cd /tmp && timeout 100 stdbuf -oL -eL $B/volcast_gpu_tests >"$RES/gpu_tests.log" 2>&1; echo "rc=$?" >>"$RES/gpu_tests.log") &
(cd /tmp && timeout 55 compute-sanitizer --tool memcheck --leak-check full --error-exitcode 9 \
  $B/volcast_gpu_tests --gtest_brief=1 --gtest_filter="$MEM" >"$RES/memcheck.log" 2>&1
  echo "rc=$?" >>"$RES/memcheck.log") &
(cd /tmp && timeout 55 compute-sanitizer --tool racecheck --error-exitcode 9 \
  $B/volcast_gpu_tests --gtest_brief=1 --gtest_filter="$RACE" >"$RES/racecheck.log" 2>&1
  echo "rc=$?" >>"$RES/racecheck.log") &
wait
grep -E "^\[  (PASSED|FAILED) |^\[  FAILED|tests ran|^rc=" "$RES/gpu_tests.log" | tee -a "$RES/summary.log"
for t in memcheck racecheck; do
  echo "$t: $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY|LEAK SUMMARY|PASSED|FAILED|^rc=' "$RES/$t.log" | tr '\n' ' ')" |
    tee -a "$RES/summary.log"
done

# 1b. CPU against CUDA through the CLI on every dataset in every mode.
log "parity: every dataset, every mode"
timeout 150 bash bench/parity/parity_all.sh $B "$R/data" "$RES/parity" >"$RES/parity.log" 2>&1
tail -1 "$RES/parity.log" | tee -a "$RES/summary.log"

pack
# 2. issue 5: the renderer's benchmark (256^3, 512^3, 1024^3 x 512^2..2048^2, shaded/unshaded, steps).
pack
log "bench_cuda_render"
(cd /tmp && timeout 90 stdbuf -oL -eL $B/bench_cuda_render --frames 50 --json "$RES/bench_cuda_render.json" \
  >"$RES/bench_cuda_render.log" 2>&1; echo "rc=$?" >>"$RES/bench_cuda_render.log")
tail -3 "$RES/bench_cuda_render.log" | tee -a "$RES/summary.log"

# 3. issue 6: `volcast bench` on the real datasets and procedural sweeps.
pack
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
add AVM $R/data/VolumeRenderingData/Prism/AVM.nii.gz 337 319 154 0.5469 0.5469 1.0 ct-bone
add carp $R/data/MRIcroGL10_OLD/carp.nii.gz 256 512 256 1 1 1 ct-soft-bone
add heptane $S/heptane.nii.gz 302 302 302 1 1 1 cool-warm
mkdir -p "$RES/stream"
(cd /tmp && timeout 60 stdbuf -oL -eL $B/volcast bench --out "$RES/stream" --datasets /tmp/data/manifest.txt \
  --time-limit 40 --frames 8 --warmup 1 --cpu-frames 2 >"$RES/stream/stdout.log" 2>&1
  echo "rc=$?" >>"$RES/stream/stdout.log")
tail -3 "$RES/stream/stdout.log" | tee -a "$RES/summary.log"

# 4. issue 7: in-core vs bricked, upload bandwidth, a large on-disk volume.
pack
log "bench_cuda_ooc"
(cd /tmp && timeout 45 stdbuf -oL -eL $B/bench_cuda_ooc --frames 10 --warmup 2 --large-gib 4 --large-budget-gib 1 \
  --large-path /tmp/large.raw --json "$RES/bench_cuda_ooc.json" >"$RES/bench_cuda_ooc.log" 2>&1
  echo "rc=$?" >>"$RES/bench_cuda_ooc.log")
tail -3 "$RES/bench_cuda_ooc.log" | tee -a "$RES/summary.log"
rm -f /tmp/large.raw

# 5. issue 8: input-to-frame latency of `volcast serve --backend cuda` (scripted WebSocket client).
pack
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
  for size in 1024 512; do
    for c in 1 8; do
      echo "== ${size}x${size}, $c client(s)"
      timeout 12 $B/volcast_ws_client --port "$port" --clients $c --frames 100 --final-every 20 \
        --size ${size}x${size} --timeout-s 10 --json "$RES/latency-$size-c$c.json"
    done
  done
  kill $pid
) >"$RES/latency.log" 2>&1
tail -24 "$RES/latency.log" >>"$RES/summary.log"
# 6. issue 5: what limits the kernel (ncu works there with --clock-control none).
pack
log "ncu"
(cd /tmp && timeout 40 ncu --clock-control none --kernel-name regex:renderTilesKernel --launch-count 4 \
  --section SpeedOfLight --section Occupancy --section LaunchStats --section MemoryWorkloadAnalysis \
  --section WarpStateStats --section SchedulerStats \
  $B/bench_cuda_render --ncu --frames 1 >"$RES/ncu.txt" 2>&1; echo "rc=$?" >>"$RES/ncu.txt")
tail -2 "$RES/ncu.txt" | tee -a "$RES/summary.log"
pack
log "done"
pack
