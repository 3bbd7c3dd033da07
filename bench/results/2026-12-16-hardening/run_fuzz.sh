#!/usr/bin/env bash
# The long fuzz campaign of issue 18 (outside CI): every libFuzzer target of fuzz/ from its seed
# corpus and regression inputs, until RUNS executions or MAX_SECONDS, with the CI step's limits
# (ASan + UBSan + LeakSanitizer, -rss_limit_mb=2048, -timeout=10, inputs up to 64 KiB).
# Writes fuzz-<target>.log and summary.md here. Usage (from the repository root, after
# `cmake -S fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ && cmake --build build/fuzz`):
#   RUNS=1000000 MAX_SECONDS=1800 nice -n 19 bash bench/results/2026-12-16-hardening/run_fuzz.sh
# (TARGETS="nrrd vdb" SHARD=a ... runs a subset into fuzz-summary-a.md.)
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
out="${OUT:-bench/results/2026-12-16-hardening}"  # a later campaign: OUT=its results folder
runs="${RUNS:-1000000}"
seconds="${MAX_SECONDS:-1800}"
bin="${FUZZ_BIN:-build/fuzz}"
part="$out/summary${SHARD:+-$SHARD}.md.part"  # SHARD: run several target lists side by side
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
{
  echo "| target | executions | seconds | exec/s | corpus (start → end) | peak RSS MB | result |"
  echo "|---|---|---|---|---|---|---|"
} >"$part"
for target in ${TARGETS:-$(cat "$bin/targets.txt")}; do
  corpus="$work/corpus-$target"
  mkdir -p "$corpus" "$work/art-$target"
  cp fuzz/corpus/"$target"/* "$corpus"/ 2>/dev/null || true
  [ -d fuzz/regressions/"$target" ] && cp fuzz/regressions/"$target"/* "$corpus"/ 2>/dev/null
  start=$(ls "$corpus" | wc -l)
  extra=()
  [ "$target" = vdb ] && extra=(-malloc_limit_mb=1048576)  # see .ci/steps/fuzz.sh
  log="$out/fuzz-$target.log"
  t0=$SECONDS
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
    LSAN_OPTIONS=suppressions="$PWD/fuzz/lsan.supp":print_suppressions=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bin/fuzz_$target" "$corpus" -runs="$runs" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/art-$target/" \
    "${extra[@]}" >"$work/$target.full.log" 2>&1
  rc=$?
  # Keep the end of the log (the full one can be hundreds of MB of NEW/REDUCE lines).
  tail -n 80 "$work/$target.full.log" >"$log"
  n=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  end=$(ls "$corpus" | wc -l)
  dt=$((SECONDS - t0))
  result="no finding"
  if [ $rc -ne 0 ]; then
    result="FINDING (see fuzz-$target.log)"
    for a in "$work/art-$target"/*; do
      [ -e "$a" ] && cp "$a" "$out/finding-$target-$(basename "$a")"
    done
  fi
  echo "| fuzz_$target | $n | $dt | $(( dt > 0 ? ${n/\?/0} / dt : 0 )) | $start → $end | $rss | $result |" \
    >>"$part"
  echo "fuzz_$target: $n executions in ${dt}s, $result"
done
mv "$part" "$out/fuzz-summary${SHARD:+-$SHARD}.md"
