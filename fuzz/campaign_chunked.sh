#!/usr/bin/env bash
# A long libFuzzer campaign for one target in fresh processes of CHUNK executions each, over one
# corpus that persists between them. Why: OpenVDB leaks a node chain per malformed file inside
# its own readTopology (fuzz/lsan.supp), which a single process accumulates until
# -rss_limit_mb stops it (2026-12-17: 2 073 MB after 221 405 executions); a fresh process per
# chunk keeps each within the CI step's limits without raising them. Stops at RUNS executions,
# after SECONDS, or at the first finding (its input copied to OUT).
#   TARGET=vdb RUNS=1000000 CHUNK=100000 SECONDS_MAX=3600 OUT=dir bash fuzz/campaign_chunked.sh
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
target=${TARGET:-vdb}
runs=${RUNS:-1000000}
chunk=${CHUNK:-100000}
limit=${SECONDS_MAX:-3600}
out=${OUT:?OUT: the results folder}
bin=${FUZZ_BIN:-build/fuzz}/fuzz_$target
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
corpus=$work/corpus
mkdir -p "$corpus" "$work/art"
cp fuzz/corpus/"$target"/* fuzz/regressions/"$target"/* "$corpus"/ 2>/dev/null
extra=()
[ "$target" = vdb ] && extra=(-malloc_limit_mb=1048576)  # as .ci/steps/fuzz.sh
echo "| chunk | executions | total | seconds | corpus | peak RSS MB | result |" >"$out/chunks.md"
echo "|---|---|---|---|---|---|---|" >>"$out/chunks.md"
total=0 i=0 t0=$SECONDS
while [ "$total" -lt "$runs" ] && [ $((SECONDS - t0)) -lt "$limit" ]; do
  i=$((i + 1))
  left=$((limit - (SECONDS - t0)))
  n=$((runs - total < chunk ? runs - total : chunk))
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
    LSAN_OPTIONS=suppressions="$PWD/fuzz/lsan.supp":print_suppressions=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bin" "$corpus" -runs="$n" -max_total_time="$left" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/art/" "${extra[@]}" \
    >"$work/chunk.log" 2>&1
  rc=$?
  done_n=$(grep -o 'number_of_executed_units: *[0-9]*' "$work/chunk.log" | grep -o '[0-9]*$')
  rss=$(grep -o 'peak_rss_mb: *[0-9]*' "$work/chunk.log" | grep -o '[0-9]*$')
  total=$((total + ${done_n:-0}))
  result="no finding"
  [ $rc -ne 0 ] && result="FINDING"
  echo "| $i | ${done_n:-?} | $total | $((SECONDS - t0)) | $(ls "$corpus" | wc -l) | ${rss:-?} | $result |" \
    >>"$out/chunks.md"
  tail -n 60 "$work/chunk.log" >"$out/last-chunk.log"
  if [ $rc -ne 0 ]; then
    cp "$work"/art/* "$out"/ 2>/dev/null
    break
  fi
done
echo "fuzz_$target: $total executions in $((SECONDS - t0)) s over $i processes"
