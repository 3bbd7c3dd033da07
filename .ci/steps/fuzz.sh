#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) and runs each for a bounded time
# (FUZZ_SECONDS, default 20) from the seed corpus. Fails on any crash, leak, timeout or
# sanitizer report and prints the reproducer; findings worth keeping go to fuzz/regressions/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
seconds="${FUZZ_SECONDS:-20}"
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found (scripts/packages.d/io.txt lists clang, libclang-rt-14-dev); skipped"
  exit 0
fi
build=build/fuzz
cmake -S fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" -j"$(nproc)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
status=0
summary=""
for target in $(cat "$build/targets.txt"); do
  corpus="$work/corpus-$target"
  mkdir -p "$corpus" "$work/artifacts-$target"
  cp fuzz/corpus/"$target"/* "$corpus"/ 2>/dev/null || true
  [ -d fuzz/regressions/"$target" ] && cp fuzz/regressions/"$target"/* "$corpus"/ 2>/dev/null || true
  log="$work/$target.log"
  # OpenVDB allocates a zip block's stated size before reading it (a corrupt size asks for
  # gigabytes that stay untouched: the read ends at the file's bytes); RSS stays limited.
  extra=()
  [ "$target" = vdb ] && extra=(-malloc_limit_mb=1048576)
  echo "== fuzz_$target for ${seconds}s"
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
     LSAN_OPTIONS=suppressions="$PWD/fuzz/lsan.supp":print_suppressions=0 \
     UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     "$build/fuzz_$target" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -max_len=65536 -artifact_prefix="$work/artifacts-$target/" -print_final_stats=1 "${extra[@]}" \
       >"$log" 2>&1; then
    runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')"
    summary+="  fuzz_$target: $runs executions, no crash"$'\n'
  else
    status=1
    tail -n 60 "$log"
    for a in "$work/artifacts-$target"/*; do
      [ -e "$a" ] || continue
      echo "reproducer ($target): $a"
      base64 -w0 "$a" | head -c 4000
      echo
    done
    summary+="  fuzz_$target: FAILED (see the log above)"$'\n'
  fi
done
echo "fuzz summary:"
printf "%s" "$summary"
exit "$status"
