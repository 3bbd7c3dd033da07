#!/usr/bin/env bash
# Strong scaling of data-parallel rendering on one host (issue 15, docs/distributed.md): the CPU
# backend, 1..MAX ranks, one volume read in ranges from a raw file, and IceT's compositing time
# against image size. Meant for the 16-core GPU machine (1024^3, ranks 1..16); on the 2-core
# development VM use N=256 or 512 and MAX=4. Threads per rank = cores / ranks (at least 1).
#   [BIN=build/release/bin] [N=1024] [MAX=16] [RANKS="1 2 4 8 12 16"] [SIZES=512,1024,2048]
#   [OUT=bench-out/mpi] bash bench/mpi/strong_scaling.sh
# Writes OUT/strong_scaling.jsonl (one JSON object per ranks x image size) and the table on stdout.
set -euo pipefail
BIN=${BIN:-build/release/bin}
N=${N:-1024}
MAX=${MAX:-16}
OUT=${OUT:-bench-out/mpi}
SIZES=${SIZES:-512,1024,2048}
FRAMES=${FRAMES:-5}
VOLUME=${VOLUME:-/tmp/volcast_gauss_${N}.raw}
mkdir -p "$OUT"
cores=$(nproc)
[ -f "$VOLUME" ] || "$BIN/bench_mpi" --write "$VOLUME" --n "$N"
root=()
[ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
{
  echo "# $(date -u +%F) $(hostname), $cores cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs))"
  echo "# $N^3 u8, DVR shaded, ct-soft-bone, conservative skipping, images $SIZES, $FRAMES frames (median)"
} | tee "$OUT/strong_scaling.txt"
for ranks in ${RANKS:-1 2 4 8 12 16}; do
  [ "$ranks" -le "$MAX" ] || continue
  threads=$((cores / ranks))
  [ "$threads" -ge 1 ] || threads=1
  mpirun "${root[@]}" --oversubscribe --bind-to none -np "$ranks" "$BIN/bench_mpi" "$VOLUME" \
    --dims "$N,$N,$N" --sizes "$SIZES" --frames "$FRAMES" --threads "$threads" \
    --json "$OUT/strong_scaling.jsonl" | tee -a "$OUT/strong_scaling.txt"
done
