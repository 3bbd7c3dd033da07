#!/usr/bin/env bash
# Sets up, builds (Release) and renders the demo: a shaded 3D Shepp-Logan phantom, 256^3.
# Extra arguments go to `volcast render` (e.g. a volume file, --size 1024x1024, --backend cpu).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
cmake --preset release -G Ninja >/dev/null
cmake --build build/release -j"$(nproc)" >/dev/null
./build/release/bin/volcast render -o "${VOLCAST_DEMO_OUTPUT:-volcast-demo.png}" "$@"
