#!/usr/bin/env bash
# One call on the GPU machine for everything the GPU issue needs, from binaries built on the
# workstation (the ci preset builds the CUDA backend for sm_90 + PTX): GPU tests with
# compute-sanitizer memcheck and racecheck, CPU/CUDA parity on every dataset, bench_cuda_render
# (the peer workload first), `volcast bench`, bench_cuda_ooc, the viewer's latency with the CUDA
# backend, an ncu profile of the render kernel. Steps run in order of importance; a step runs only
# if its time cap fits in what is left of BUDGET seconds, so a short lease still runs the first.
#
# Only 8 files come back from the device tool: every result goes under $RES, and after each step
# $RES is packed into the one tarball $OUT/results.tar.gz (written under a temporary name, then
# renamed, so a call cut short returns the last complete pack).
#
# Prepare on the workstation with bench/device_all_prep.sh; there: bash bench/device_all_run.sh [BUDGET]
set -u
BUDGET=${1:-560}
STEPS=${STEPS:-tests parity render bench ooc latency cpu python mpi ncu}
OUT=${OUT:-/tmp/out}
RES=/tmp/res
R=$PWD/.devtree/run
REPO=$PWD # the repository root (steps run in /tmp)
D=/tmp/vc/data # the datasets, unpacked from the pack
B=/tmp/vc/bin
mkdir -p "$OUT" "$RES" /tmp/vc
t0=$(date +%s)
elapsed() { echo $(($(date +%s) - t0)); }
log() { echo "== [$(elapsed)s] $*" | tee -a "$RES/summary.log"; }
pack() {
  tar -C "$RES" -czf "$OUT/results.tar.gz.part" . && mv "$OUT/results.tar.gz.part" "$OUT/results.tar.gz"
  cp "$RES/summary.log" "$OUT/summary.log"
}
# runs `timeout CAP cmd...` in /tmp with line-buffered output into LOG, then appends rc=
capped() { # CAP LOG cmd...
  local cap=$1 logf=$2
  shift 2
  (cd /tmp && timeout "$cap" stdbuf -oL -eL "$@" >"$logf" 2>&1; echo "rc=$?" >>"$logf")
}

step_tests() { # 1. the whole GPU suite, and the sanitizers on subsets that run every kernel variant
  local mem="CudaBackend.*:CudaWorklist.*:CudaParity.SheppLoganU8:CudaParity.CarotidF32BigEndian:StreamPipeline.*:OocGpu.ALinearRamp*:OocGpu.AMovingCamera*:OocGpu.TooSmall*"
  local race="CudaWorklist.*:CudaParity.SheppLoganU8:CudaParity.TileShapes*:StreamPipeline.GpuStageOne*:OocGpu.ALinearRamp*"
  capped 100 "$RES/gpu_tests.log" $B/volcast_gpu_tests &
  capped 80 "$RES/memcheck.log" compute-sanitizer --tool memcheck --leak-check full --error-exitcode 9 \
    $B/volcast_gpu_tests --gtest_brief=1 --gtest_filter="$mem" &
  capped 80 "$RES/racecheck.log" compute-sanitizer --tool racecheck --error-exitcode 9 \
    $B/volcast_gpu_tests --gtest_brief=1 --gtest_filter="$race" &
  wait
  grep -E "^\[  (PASSED|FAILED) |^\[  FAILED|tests ran|^rc=" "$RES/gpu_tests.log" | tee -a "$RES/summary.log"
  for t in memcheck racecheck; do
    echo "$t: $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY|LEAK SUMMARY|PASSED|FAILED|^rc=' "$RES/$t.log" | tr '\n' ' ')" |
      tee -a "$RES/summary.log"
  done
}

step_parity() { # 1b. CPU against CUDA through the CLI on every dataset in every mode
  timeout 150 bash bench/parity/parity_all.sh $B "$D" "$RES/parity" >"$RES/parity.log" 2>&1
  tail -1 "$RES/parity.log" | tee -a "$RES/summary.log"
}

step_render() { # 2. the peer workload, then 256^3..1024^3 x 512^2..2048^2, shaded/unshaded, steps
  capped 90 "$RES/bench_cuda_render.log" $B/bench_cuda_render --frames 50 --json "$RES/bench_cuda_render.json"
  grep -E "^  peer" "$RES/bench_cuda_render.log" | tee -a "$RES/summary.log"
  tail -3 "$RES/bench_cuda_render.log" | tee -a "$RES/summary.log"
}

step_bench() { # 3. `volcast bench`: the seed's experiments on real datasets and procedural sweeps
  mkdir -p /tmp/data "$RES/stream"
  : >/tmp/data/manifest.txt
  add() { # name file X Y Z sx sy sz tf
    [ -f "$2" ] || return 0
    gunzip -c "$2" >"/tmp/data/$1.nii"
    echo "$1 /tmp/data/$1.nii $3 $4 $5 u8 352 $6 $7 $8 $9" >>/tmp/data/manifest.txt
  }
  local s=$D/VolumeRenderingData/OpenSciVis
  add bonsai $s/bonsai.nii.gz 256 256 256 1 1 1 ct-soft-bone
  add engine $s/engine.nii.gz 256 256 128 1 1 1 ct-bone
  add AVM $D/VolumeRenderingData/Prism/AVM.nii.gz 337 319 154 0.5469 0.5469 1.0 ct-bone
  add carp $D/MRIcroGL10_OLD/carp.nii.gz 256 512 256 1 1 1 ct-soft-bone
  add heptane $s/heptane.nii.gz 302 302 302 1 1 1 cool-warm
  capped 60 "$RES/stream/stdout.log" $B/volcast bench --out "$RES/stream" --datasets /tmp/data/manifest.txt \
    --time-limit 40 --frames 8 --warmup 1 --cpu-frames 2
  tail -3 "$RES/stream/stdout.log" | tee -a "$RES/summary.log"
}

step_ooc() { # 4. in-core vs bricked, upload bandwidth, a large on-disk volume
  capped 45 "$RES/bench_cuda_ooc.log" $B/bench_cuda_ooc --frames 10 --warmup 2 --large-gib 4 \
    --large-budget-gib 1 --large-path /tmp/large.raw --json "$RES/bench_cuda_ooc.json"
  tail -3 "$RES/bench_cuda_ooc.log" | tee -a "$RES/summary.log"
  rm -f /tmp/large.raw
}

step_latency() { # 5. input-to-frame latency of `volcast serve --backend cuda` (scripted client)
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
}

step_cpu() { # 5b. the CPU fast path on the machine's cores (issue 12: scaling over 1 thread)
  capped 45 "$RES/cpu_scaling.log" bash -c "$B/bench_cpu_peer_bench --write-raw /tmp/g256.raw &&
    $B/bench_cpu_peer_bench --raw /tmp/g256.raw --modes dvr,mip --steps 1.0 --threads 16,8,4,2,1 \
      --paths fast --ess conservative --reps 7 --json $RES/cpu_scaling.json"
  tail -14 "$RES/cpu_scaling.log" >>"$RES/summary.log"
}

step_python() { # 5c. the Python module there: device arrays on the GPU, overhead with CUDA (issue 14)
  if [ ! -d /tmp/vc/pylib ]; then
    log "python: skipped (the pack has no static libraries: see bench/device_all_prep.sh)"
    return
  fi
  capped 150 "$RES/python.log" bash -c "ARCHIVES=/tmp/vc/pylib LIBS=/tmp/vc/lib OUT=/tmp/vc/py \
      bash $REPO/bench/device_python.sh && export PYTHONPATH=/tmp/vc/py && { \
    VOLCAST_CLI=$B/volcast VOLCAST_SHARED_DATA=$D python3 -m pytest -v -p no:cacheprovider \
      $REPO/python/tests; python3 $REPO/bench/python_overhead.py $RES/python_overhead_cuda.json \
      --backend cuda; }"
  tail -30 "$RES/python.log" >>"$RES/summary.log"
}

step_mpi() { # 5c. data-parallel CPU rendering, 1..16 ranks on a 1024^3 volume (issue 15)
  if ! command -v mpirun >/dev/null || [ ! -x $B/bench_mpi ]; then
    log "mpi: skipped (mpirun here: $(command -v mpirun || echo none); bench_mpi in the pack: $([ -x $B/bench_mpi ] && echo yes || echo no))"
    return
  fi
  capped 80 "$RES/mpi_scaling.log" env BIN=$B N=1024 MAX=16 RANKS="1 2 4 8 16" SIZES=512,1024 \
    FRAMES=3 OUT=$RES/mpi bash "$REPO/bench/mpi/strong_scaling.sh"
  tail -14 "$RES/mpi_scaling.log" >>"$RES/summary.log"
}

step_ncu() { # 6. what limits the kernel (ncu works there with --clock-control none)
  capped 40 "$RES/ncu.txt" ncu --clock-control none --kernel-name regex:renderTilesKernel --launch-count 4 \
    --section SpeedOfLight --section Occupancy --section LaunchStats --section MemoryWorkloadAnalysis \
    --section WarpStateStats --section SchedulerStats $B/bench_cuda_render --ncu --frames 1
  tail -2 "$RES/ncu.txt" | tee -a "$RES/summary.log"
}

# The cap of each step (seconds): a step starts only when it fits in what is left.
declare -A CAP=([tests]=100 [parity]=150 [render]=90 [bench]=70 [ooc]=50 [latency]=55 [cpu]=45
  [python]=150 [mpi]=80 [ncu]=40)

tar -C /tmp/vc -xJf "$R/pack.tar.xz" || { log "unpack failed"; pack; exit 1; }
export LD_LIBRARY_PATH=/tmp/vc/lib:/usr/local/cuda/lib64
export PATH=/usr/local/cuda/bin:$PATH
export VOLCAST_DATA_DIR=$D
{
  date -u +%FT%TZ
  nvidia-smi --query-gpu=name,driver_version,memory.total,memory.free,clocks.max.sm --format=csv
  nproc
  free -g | head -2
  df -h /tmp | tail -1
  command -v compute-sanitizer ncu nsys mpirun
  mpirun --version 2>&1 | head -1
  echo "budget ${BUDGET}s, steps: $STEPS"
} >"$RES/env.log" 2>&1
cat "$RES/env.log" >>"$RES/summary.log"
pack
for s in $STEPS; do
  if [ ! -x $B/volcast ] && [[ " parity bench latency python " == *" $s "* ]]; then
    log "$s: skipped (the pack has no CLI: see bench/device_all_prep.sh)"
    continue
  fi
  if [ $(($(elapsed) + ${CAP[$s]})) -gt "$BUDGET" ]; then
    log "$s: skipped (cap ${CAP[$s]}s, $((BUDGET - $(elapsed)))s left of ${BUDGET}s)"
    continue
  fi
  log "$s"
  "step_$s"
  pack
done
log "done"
pack
