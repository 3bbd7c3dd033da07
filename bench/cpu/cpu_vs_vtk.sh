#!/usr/bin/env bash
# volcast's CPU backend against VTK's CPU ray caster (issue 12), in one run:
#   bench/cpu/cpu_vs_vtk.sh [BUILD_DIR] [OUT_DIR] [REPS] [MODES] [ROUNDS]
# writes the 256^3 u8 12-Gaussian field (testing::gaussianField) to OUT_DIR/gaussian256.raw, then
# per mode renders it with VTK's vtkFixedPointVolumeRayCastMapper (bench/cpu/vtk_peer.py, Debian
# python3-vtk9 offscreen under xvfb-run) and with volcast (bench_cpu_peer_bench): same volume,
# camera, TF, 512^2, sample distances 1.28 / 1.0 / 0.5 voxels, 2 threads and 1; VTK and volcast
# alternate mode by mode so that a change of machine load hits both. Then
# bench/cpu/vtk_ratio.py writes OUT_DIR/ratio.md and ratio.json (VTK ms / volcast ms).
# ROUNDS (default 3) repeats the whole alternation; each side's time per row is its fastest
# round's median (the shared dev VM's neighbours slow either side by up to 2x for minutes at a
# time), and ratio.md shows each side's spread over the rounds. The reference path runs in the
# first round only.
# Needs: xvfb-run, /usr/bin/python3 with vtk (apt-get install python3-vtk9 xvfb).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
BUILD=${1:-build/release}
OUT=${2:-bench-out/cpu-vs-vtk}
REPS=${3:-7}
MODES=${4:-dvr,dvr-shaded,mip,iso}
ROUNDS=${5:-3}
STEPS=1.28,1.0,0.5
THREADS=2,1
mkdir -p "$OUT"
{
  echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $0 $*"
  echo "commit: $(git rev-parse HEAD 2>/dev/null || echo unknown)"
  echo "uptime: $(uptime)"
  lscpu | grep -E "Model name|^CPU\(s\)|MHz|L[123]"
  echo "vtk: $(/usr/bin/python3 -c 'from vtkmodules.vtkCommonCore import vtkVersion; print(vtkVersion.GetVTKVersion())' 2>/dev/null)"
} > "$OUT/machine.txt"
"$BUILD/bin/bench_cpu_peer_bench" --write-raw "$OUT/gaussian256.raw"
# VTK 9.1 under xvfb at times loses its X server when a process opens its second render window
# ("bad X server connection", MIP, 2026-12-18, even with each window finalized): every config
# runs in a process of its own (and is retried once); a config that still fails is left out of
# the ratio, and the run goes on.
vtk_run() { # MODE ROUND
  local t s f
  for t in ${THREADS//,/ }; do
    for s in ${STEPS//,/ }; do
      f="$OUT/vtk-$1-r$2-t$t-s$s.json"
      for attempt in 1 2; do
        xvfb-run -a -n 147 -s "-screen 0 1024x768x24" /usr/bin/python3 bench/cpu/vtk_peer.py \
          --raw "$OUT/gaussian256.raw" --modes "$1" --steps "$s" --threads "$t" \
          --reps "$REPS" --json "$f" 2>&1 | grep -v "^$" | tee -a "$OUT/vtk.log" || true
        [ -s "$f" ] && break
        echo "vtk $1 threads $t step $s: attempt $attempt failed" | tee -a "$OUT/vtk.log"
      done
    done
  done
}
for round in $(seq "$ROUNDS"); do
  paths=fast
  [ "$round" = 1 ] && paths=fast,reference
  for mode in ${MODES//,/ }; do
    echo "== round $round: $mode ($(uptime | sed 's/.*load/load/'))"
    vtk_run "$mode" "$round"
    "$BUILD/bin/bench_cpu_peer_bench" --raw "$OUT/gaussian256.raw" --modes "$mode" --steps $STEPS \
      --threads $THREADS --paths "$paths" --ess conservative --reps "$REPS" \
      --json "$OUT/volcast-$mode-r$round.json" | tee -a "$OUT/volcast.log"
  done
done
echo "uptime after: $(uptime)" >> "$OUT/machine.txt"
/usr/bin/python3 bench/cpu/vtk_ratio.py "$OUT"
