#!/usr/bin/env bash
# The issue-18 cases that cost memory, time or data, run through two builds of the CLI (BEFORE,
# AFTER) with the peak memory and time of each; writes repro.md here. Each case is limited (60 s,
# 4 GiB of address space) so that the unfixed build cannot take the machine down.
#   BEFORE=/path/to/old/volcast AFTER=build/ci/bin/volcast bash bench/results/2026-12-16-hardening/run_repro.sh
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
out="$PWD/bench/results/2026-12-16-hardening/repro.md"
data="${VOLCAST_DATA:-$PWD/../shared/data}"
before="$(realpath "${BEFORE:?}")" after="$(realpath "${AFTER:-build/ci/bin/volcast}")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# run LABEL BINARY ARGS...: "exit / peak RSS / seconds" of one limited run in a fresh folder;
# the binary runs the ARGS, or stands where an ARG is @BIN@.
run() {
  local dir="$work/$1" bin="$2" cmd=()
  shift 2
  for a in "$@"; do [ "$a" = @BIN@ ] && cmd+=("$bin") || cmd+=("$a"); done
  [[ " $* " == *" @BIN@ "* ]] || cmd=("$bin" "${cmd[@]}")
  rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || return
  setup_case
  /usr/bin/time -f "%x %M %e" -o time.txt bash -c \
    'ulimit -v 4194304; exec timeout -s KILL 60 "$@"' _ "${cmd[@]}" >out.txt 2>err.txt
  read -r code rss secs < <(tail -n 1 time.txt)
  grep -q "terminated by signal" time.txt && code="signal $(grep -o 'signal [0-9]*' time.txt | cut -d' ' -f2)"
  [ "$code" = 137 ] && code="killed at 60 s"
  [ "$code" = 124 ] && code="124 (TERM)"
  [ "$code" = 135 ] || [ "$code" = "signal 7" ] && code="SIGBUS"
  printf "%s, %s MB, %s s%s" "$code" "$((rss / 1024))" "$secs" "$(check_case)"
  cd "$work" || return
}
row() {  # row NAME ARGS... (with setup_case/check_case defined for it)
  echo "| $1 | $(run before "$before" "${@:2}") | $(run after "$after" "${@:2}") |" >>"$out"
}
{
  echo "# issue 18: the reported cases, before and after"
  echo
  echo "BEFORE: \`$before\`; AFTER: \`$after\`; $(nproc) cores, $(date -u +%F)."
  echo "Each cell: exit status, peak RSS, wall time (and what the case checks)."
  echo
  echo "| case | before | after |"
  echo "|---|---|---|"
} >"$out"

setup_case() { cp "$data"/vtk-data/HeadMRVolume.* . && chmod u+w HeadMRVolume.*; }
check_case() { cmp -s HeadMRVolume.raw "$data/vtk-data/HeadMRVolume.raw" && echo "; input intact" || echo "; **input destroyed**"; }
row "convert X.mhd --encoding raw X.nhdr (the output's data file is the input's)" \
  convert HeadMRVolume.mhd --encoding raw HeadMRVolume.nhdr

setup_case() { :; }
check_case() { ls -A | grep -q -v -E '^(out|err|time)\.txt$' && echo "; **left: $(ls -A | grep -v -E '^(out|err|time)\.txt$' | tr '\n' ' ')**" || echo "; nothing left"; }
row "timeout -s TERM 1.6 convert heptane.nii.gz h.nrrd" \
  timeout -s TERM 1.6 @BIN@ convert "$data/VolumeRenderingData/OpenSciVis/heptane.nii.gz" h.nrrd

setup_case() { head -c $((96 * 96 * 96)) /dev/urandom >v.raw; (sleep 1; truncate -s 0 v.raw) & }
check_case() { echo; }
row "render v.raw --step 0.05, truncated to 0 bytes after 1 s" \
  render v.raw --dims 96,96,96 --type u8 --step 0.05 --size 192 --ess none -o a.png

setup_case() { python3 -c "open('deep.json', 'w').write('{\"points\": ' + '[' * 100000 + ']' * 100000 + '}')"; }
row "render --tf deep.json (100 000 levels of '[')" render --demo-size 32 --size 32 --tf deep.json -o a.png

setup_case() { :; }
row "info /dev/zero --format raw --dims 8,8,8 --type u8" info /dev/zero --format raw --dims 8,8,8 --type u8

setup_case() { head -c 300 "$data/openvdb-js/smoke.vdb" >t.vdb; }
row "info t.vdb (the first 300 bytes of smoke.vdb)" info t.vdb

setup_case() {
  python3 - <<'PY'
import zipfile
with zipfile.ZipFile("bomb.zip", "w", zipfile.ZIP_DEFLATED, compresslevel=9) as z:
    with z.open("slice.dcm", "w", force_zip64=False) as f:
        chunk = bytes(1 << 20)
        for _ in range(500):
            f.write(chunk)
PY
}
check_case() { echo "; zip $(($(stat -c %s bomb.zip) / 1024)) KB"; }
row "info bomb.zip (500 MB of zeros in one member)" info bomb.zip

setup_case() {
  python3 -c "
import struct, random
random.seed(1)
v = [random.randrange(1000) / 10 for _ in range(32 ** 3)]
v[0], v[1] = 3.4e38, -3.4e38
open('o.raw', 'wb').write(struct.pack('<%df' % len(v), *v))"
}
check_case() { echo "; median $(grep -o '"50": [^,]*' out.txt | cut -d' ' -f2) (true: about 50)"; }
row "info --json o.raw with two ±3.4e38 outliers (the median)" \
  info --json o.raw --dims 32,32,32 --type f32
echo "wrote $out"
