#!/usr/bin/env bash
# The server soak of issue 18 (outside CI): one `volcast serve` under CLIENTS scripted viewers
# (volcast_ws_client: each turns the camera one input at a time, every 25th input at rest for the
# full-quality PNG) for SECONDS, round after round, with the server's resident memory sampled
# every 10 s. Each client waits SOAK_PAUSE_MS between a frame and its next input. Writes rss.tsv
# (time, RSS KiB), rounds.tsv (one line per client round) and summary.md into OUT. Fails when a round saw an error or the server died.
#   bash bench/soak/server_soak.sh build/ci bench/results/DATE-soak [SECONDS=3600] [CLIENTS=8]
set -uo pipefail
build="${1:?usage: server_soak.sh BUILD_DIR OUT_DIR [SECONDS] [CLIENTS]}"
out="${2:?usage: server_soak.sh BUILD_DIR OUT_DIR [SECONDS] [CLIENTS]}"
seconds="${3:-3600}"
clients="${4:-8}"
size="${SOAK_SIZE:-128x128}"
frames="${SOAK_FRAMES:-200}"
pause="${SOAK_PAUSE_MS:-30}"  # a moving user: ~30 inputs/s per client
mkdir -p "$out"
log="$out/server.log"

"$build/bin/volcast" serve --port 0 --backend cpu --demo-size 64 --quiet >"$log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null; kill "$sampler" 2>/dev/null' EXIT
port=""
for _ in $(seq 100); do
  port="$(grep -o 'volcast serve: http://[^ ]*' "$log" | sed 's/.*:\([0-9]*\)\/\?$/\1/' | head -1)"
  [ -n "$port" ] && break
  sleep 0.2
done
[ -n "$port" ] || { echo "soak: server did not start"; cat "$log"; exit 1; }

rss() { awk '/VmRSS/ {print $2}' "/proc/$1/status" 2>/dev/null; }
t0=$SECONDS
echo -e "seconds\trss_kib" >"$out/rss.tsv"
(while kill -0 "$server" 2>/dev/null; do
  echo -e "$((SECONDS - t0))\t$(rss "$server")" >>"$out/rss.tsv"
  sleep 10
done) &
sampler=$!

echo -e "round\tstart_s\tseconds\texit\tinputs\tfailed_clients" >"$out/rounds.tsv"
round=0 failures=0
while [ $((SECONDS - t0)) -lt "$seconds" ]; do
  round=$((round + 1))
  start=$((SECONDS - t0))
  json="$out/.round.json"
  "$build/bin/volcast_ws_client" --port "$port" --clients "$clients" --frames "$frames" \
    --final-every 25 --pause-ms "$pause" --size "$size" --timeout-s 120 --json "$json" >"$out/.round.log" 2>&1
  rc=$?
  inputs=$(/usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); \
print(r['inputToCoarseFrameMs']['count'] + r['inputToFinalFrameMs']['count'], r['failedClients'])" \
    "$json" 2>/dev/null || echo "? ?")
  echo -e "$round\t$start\t$((SECONDS - t0 - start))\t$rc\t${inputs// /$'\t'}" >>"$out/rounds.tsv"
  if [ $rc -ne 0 ]; then
    failures=$((failures + 1))
    cp "$out/.round.log" "$out/failed-round-$round.log"
  fi
  kill -0 "$server" 2>/dev/null || { echo "soak: the server died in round $round"; break; }
done
alive=no
kill -0 "$server" 2>/dev/null && alive=yes
sleep 11  # one more sample after the last round
kill "$sampler" 2>/dev/null
rm -f "$out/.round.json" "$out/.round.log"

/usr/bin/python3 - "$out" "$round" "$failures" "$alive" "$clients" "$size" <<'EOF'
import sys, statistics
out, rounds, failures, alive, clients, size = sys.argv[1:]
rows = [l.split('\t') for l in open(f'{out}/rss.tsv').read().split('\n')[1:] if l.strip()]
rss = [(int(t), int(r)) for t, r in rows if r]
n = len(rss)
first = [r for _, r in rss[n // 10: n // 5]] or [rss[0][1]]   # after warm-up: 10-20 % of the run
last = [r for _, r in rss[-max(1, n // 10):]]
inputs = sum(int(l.split('\t')[4]) for l in open(f'{out}/rounds.tsv').read().split('\n')[1:]
             if l.strip() and l.split('\t')[4].isdigit())
with open(f'{out}/summary.md', 'w') as f:
    f.write(f'| clients | image | duration s | rounds | inputs answered | failed rounds | server alive |'
            f' RSS KiB start | RSS KiB peak | median 10-20 % | median last 10 % |\n')
    f.write('|---|---|---|---|---|---|---|---|---|---|---|\n')
    f.write(f'| {clients} | {size} | {rss[-1][0]} | {rounds} | {inputs} | {failures} | {alive} | '
            f'{rss[0][1]} | {max(r for _, r in rss)} | {statistics.median(first):.0f} | '
            f'{statistics.median(last):.0f} |\n')
print(open(f'{out}/summary.md').read())
EOF
[ "$failures" -eq 0 ] && [ "$alive" = yes ]
