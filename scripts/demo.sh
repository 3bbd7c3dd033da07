#!/usr/bin/env bash
# Sets up, builds the volcast CLI (preset demo: Release, the CLI and what it links only -- no
# tests, benchmarks, web viewer or Python module; the CUDA backend only when a GPU is present)
# into build/demo and renders the demo: the built-in 256^3 3D Shepp-Logan head phantom with a
# see-through skull, so the inner structures show. On a terminal the build shows its progress on
# one updating line; the full build output goes to build/demo-build.log. Prints the PNG's path,
# the backend, the image size and the render time. Extra arguments go to `volcast render` and
# override the demo's (e.g. a volume file, --size 1024x1024, --backend cpu, --tf ct-bone).
# VOLCAST_DEMO_OUTPUT sets the PNG path (default volcast-demo.png in the repository root).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
log=build/demo-build.log
mkdir -p build
: >"$log"
start=$SECONDS

# Copies the build's output to the log; on a terminal, shows ninja's "[n/N] step" lines as one
# line that updates in place.
progress() {
  if [ ! -t 1 ]; then
    cat >>"$log"
    return
  fi
  local cols line
  cols="$(tput cols 2>/dev/null || echo 80)"
  while IFS= read -r line; do
    printf '%s\n' "$line" >>"$log"
    case "$line" in
      \[*/*\]*) printf '\r\033[K%s' "demo: building ${line:0:$((cols - 16))}" ;;
    esac
  done
  printf '\r\033[K'
}

# nvcc without a GPU (a build machine) would spend most of the build on kernels the demo cannot run.
cuda=AUTO
if [ ! -e /dev/nvidiactl ] && ! nvidia-smi -L >/dev/null 2>&1; then cuda=OFF; fi
echo "demo: building the volcast CLI (Release, CUDA $cuda, $(nproc) jobs; log: $log)"
if ! { cmake --preset demo -G Ninja -DVOLCAST_CUDA="$cuda" &&
  cmake --build build/demo -j"$(nproc)" --target volcast_cli; } 2>&1 | progress
then
  tail -n 40 "$log" >&2
  echo "demo: the build failed (full log: $log)" >&2
  exit 3
fi
echo "demo: built build/demo/bin/volcast in $((SECONDS - start)) s"
exec ./build/demo/bin/volcast render --tf phantom --jitter --camera 30,20,0.8 \
  -o "${VOLCAST_DEMO_OUTPUT:-volcast-demo.png}" "$@"
