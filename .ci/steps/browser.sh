#!/usr/bin/env bash
# Browser tests of `volcast serve`: Debian's headless chromium driven by playwright-core (installed
# with `npm ci` from the committed lock file, no browser download) against the freshly built
# volcast of the CI build: the viewer, hostile input, a bounded load test (RSS sampled) and the
# input-to-display latency. Then the hostile-input and a shorter load test once more against the
# ASan + UBSan build of the server, where that build exists. Results (JSON) land in
# tests/e2e/results/.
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
  viewer.test.mjs series.test.mjs robustness.test.mjs load.test.mjs latency.test.mjs

# The same hostile input, and a shorter load, against the sanitizer build (quarantine off so
# its RSS means what it says; any finding aborts the server and fails its exit-code check).
san="$(cd .. && cd .. && pwd)/build/sanitize/bin"
if [ -x "$san/volcast" ] && [ -x "$san/volcast_ws_client" ] && "$san/volcast" serve --help >/dev/null 2>&1; then
  echo "browser: hostile input and load against the ASan + UBSan server"
  VOLCAST_BIN_DIR="$san" VOLCAST_LOAD_CLIENTS=10 VOLCAST_LOAD_FRAMES=100 VOLCAST_RESULTS_TAG=-asan \
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:quarantine_size_mb=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    node --test --test-concurrency=1 --test-reporter=spec robustness.test.mjs load.test.mjs
else
  echo "browser: no sanitizer build of volcast serve at $san; its pass is skipped"
fi
