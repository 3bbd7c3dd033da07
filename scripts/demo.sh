#!/usr/bin/env bash
# Sets up, builds (Release) and renders the demo: the built-in 256^3 3D Shepp-Logan head phantom
# with a see-through skull, so the inner structures show. Prints the PNG's path, the backend, the
# image size and the render time. Extra arguments go to `volcast render` and override the demo's
# (e.g. a volume file, --size 1024x1024, --backend cpu, --tf ct-bone).
# VOLCAST_DEMO_OUTPUT sets the PNG path (default volcast-demo.png in the repository root).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
log=build/demo-build.log
mkdir -p build
if ! { cmake --preset release -G Ninja && cmake --build build/release -j"$(nproc)"; } >"$log" 2>&1
then
  tail -n 40 "$log" >&2
  echo "demo: the build failed (full log: $log)" >&2
  exit 3
fi
exec ./build/release/bin/volcast render --tf phantom --jitter --camera 30,20,0.8 \
  -o "${VOLCAST_DEMO_OUTPUT:-volcast-demo.png}" "$@"
