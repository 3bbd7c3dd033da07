#!/usr/bin/env bash
# Browser tests of `volcast serve`: Debian's headless chromium driven by playwright-core (installed
# with `npm ci` from the committed lock file, no browser download) against the freshly built
# volcast of the CI build: the viewer, hostile input, a bounded load test (RSS sampled) and the
# input-to-display latency. Results (JSON) land in tests/e2e/results/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
build="${VOLCAST_BROWSER_BUILD:-build/ci}"
if [ ! -x "$build/bin/volcast" ] || [ ! -x "$build/bin/volcast_ws_client" ]; then
  cmake --preset ci -G Ninja >/dev/null
  cmake --build build/ci -j"$(nproc)" --target volcast_cli volcast_ws_client
  build=build/ci
fi
if ! "$build/bin/volcast" serve --help >/dev/null 2>&1; then
  echo "browser: $build/bin/volcast has no 'serve' (the web viewer was switched off at configure" >&2
  echo "         time: see 'volcast: web viewer' in the CMake output; scripts/setup.sh installs it)" >&2
  exit 1
fi
if ! command -v npm >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends npm >/dev/null
fi
node_major="$(node -p 'process.versions.node.split(".")[0]')"
if [ "$node_major" -lt 20 ]; then
  echo "browser: playwright-core needs Node.js >= 20, found $(node --version)" >&2
  exit 1
fi
build="$(cd "$build" && pwd)"
[ -x /usr/bin/chromium ] || { echo "browser: /usr/bin/chromium is missing (Debian package chromium)" >&2; exit 1; }

cd tests/e2e
npm ci --no-audit --no-fund --loglevel=error
export VOLCAST_BIN_DIR="$build/bin"
node --test --test-concurrency=1 --test-reporter=spec \
  viewer.test.mjs robustness.test.mjs load.test.mjs latency.test.mjs
