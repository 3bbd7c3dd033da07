#!/usr/bin/env bash
# The C++ package as a user links it: `cmake --install` of the CI build into a temporary prefix,
# then examples/cpp built out of tree against it twice, through find_package(volcast) and
# through pkg-config, and each program renders a volume file to a PNG.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
build="${VOLCAST_PACKAGE_BUILD:-build/ci}"
if [ ! -f "$build/CMakeCache.txt" ]; then cmake --preset ci -G Ninja >/dev/null; fi
cmake --build "$build" -j"$(nproc)" --target volcast_shared volcast_cli
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
echo "package: installed into a temporary prefix: $(cd "$prefix" && find . -type f | wc -l) files"

# A small volume file (a raw file whose name gives dims and type), converted to NRRD by the
# installed CLI.
/usr/bin/python3 -c '
import sys, numpy as np
z, y, x = np.mgrid[-1:1:40j, -1:1:40j, -1:1:40j]
np.exp(-4 * (x * x + y * y + z * z)).__mul__(255).astype(np.uint8).tofile(sys.argv[1])
' "$work/ball_40x40x40_uint8.raw"
"$prefix/bin/volcast" convert "$work/ball_40x40x40_uint8.raw" "$work/ball.nrrd" >/dev/null
cmake -S examples/cpp -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/render_file" "$work/ball.nrrd" "$work/cmake.png"
echo "package: find_package(volcast) consumer rendered $(stat -c %s "$work/cmake.png") bytes"

libdir="$(dirname "$(find "$prefix" -name volcast.pc)")"
# shellcheck disable=SC2046  # pkg-config's flags are words
g++ -std=c++20 -O2 examples/cpp/render_file.cpp -o "$work/render_pc" \
  $(PKG_CONFIG_PATH="$libdir" pkg-config --cflags --libs volcast)
"$work/render_pc" "$work/ball.nrrd" "$work/pc.png"
cmp "$work/cmake.png" "$work/pc.png"
echo "package: pkg-config consumer rendered the same image"
if "$work/render_pc" "$work/missing.nrrd" "$work/x.png" 2>"$work/err.txt"; then
  echo "package: a missing file did not fail" >&2
  exit 1
fi
grep -q "missing.nrrd" "$work/err.txt"  # volcast::Error caught across the library boundary
echo "package: errors reach the consumer as volcast::Error"

# distributed.h through the same package: the consumer's MPI program under mpirun gives
# render_file's image (each rank stops its rays on its own: within 1 - 0.99, plus 8-bit rounding).
if ! grep -q "^VOLCAST_MPIEXEC:FILEPATH=/" "$build/CMakeCache.txt"; then
  echo "package: render_distributed not run: $build has no MPI rendering"
  exit 0
fi
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
timeout 120 mpirun --oversubscribe -np 3 "$work/consumer/render_distributed" "$work/ball.nrrd" \
  "$work/dist.png"
PYTHONPATH="$build/python" /usr/bin/python3 -c '
import sys, numpy as np, volcast
a, b = (volcast.read_image(p).array.astype(float) for p in sys.argv[1:])
d = np.abs(a - b).max()
print(f"package: render_distributed under mpirun -np 3 gave render_file\x27s image (max diff {d:.4f})")
sys.exit(int(d > 0.01 + 1 / 255))
' "$work/cmake.png" "$work/dist.png"
