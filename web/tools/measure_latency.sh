#!/usr/bin/env bash
# Latency of `volcast serve` without a browser (for the GPU machine, or any headless box):
# starts the server with the given arguments, runs volcast_ws_client at several image sizes
# with 1 and with 8 clients (200 interactive inputs each, every 20th at rest for the lossless
# frame), prints the tables and writes JSON per run into OUT_DIR.
#
#   web/tools/measure_latency.sh BUILD_DIR OUT_DIR [serve arguments...]
#   web/tools/measure_latency.sh build/gpu "$OUT" --backend cuda --demo-size 256
#   web/tools/measure_latency.sh build/ci results --backend cpu ../shared/data/vtk-data/ironProt.vtk
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,10p' "$0" >&2
  exit 1
fi
bin="$1/bin"
out="$2"
shift 2
sizes="${VOLCAST_LATENCY_SIZES:-256 512 1024}"
frames="${VOLCAST_LATENCY_FRAMES:-200}"
mkdir -p "$out"
log="$out/serve.log"
"$bin/volcast" serve --port 0 --quiet --max-side 2048 "$@" >"$log" 2>&1 &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true' EXIT
port=""
for _ in $(seq 600); do
  port="$(grep -o 'http://[0-9.]*:[0-9]*' "$log" | head -1 | sed 's/.*://')" || true
  [ -n "$port" ] && break
  kill -0 "$pid" 2>/dev/null || { cat "$log" >&2; exit 1; }
  sleep 0.2
done
[ -n "$port" ] || { echo "volcast serve did not start" >&2; cat "$log" >&2; exit 1; }
head -2 "$log"
for size in $sizes; do
  for clients in 1 8; do
    echo "== ${size}x${size}, $clients client(s)"
    "$bin/volcast_ws_client" --port "$port" --clients "$clients" --frames "$frames" \
      --final-every 20 --size "${size}x${size}" --timeout-s 120 \
      --json "$out/latency-${size}-c${clients}.json"
  done
done
