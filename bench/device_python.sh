#!/usr/bin/env bash
# The Python module for another interpreter than the one it was built for: the GPU machine has
# Python 3.12 with its own pybind11, the workstation 3.11. Compiles python/src/*.cpp there against
# that interpreter's headers and links them with the static libraries built here (the device
# preset's, carried in the pack) and the pack's shared libraries. Then the package's Python files
# go beside the module. Used by bench/device_all_run.sh (step python); runs here too, as a check.
#   ARCHIVES=dir-of-.a LIBS=dir-of-.so OUT=dir [PYTHON=python3] bash bench/device_python.sh
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
py=${PYTHON:-python3}
archives=${ARCHIVES:?ARCHIVES: the folder of libvolcast_*.a}
libs=${LIBS:?LIBS: the folder of the shared libraries they need}
out=${OUT:?OUT: where the package volcast/ goes}
cuda_lib=${CUDA_LIB:-/usr/local/cuda/lib64}
includes=$("$py" -m pybind11 --includes 2>/dev/null || "$py" -c \
  "import sysconfig; print('-I' + sysconfig.get_paths()['include'])")
suffix=$("$py" -c "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))")
objects=$(mktemp -d)
trap 'rm -rf "$objects"' EXIT
mkdir -p "$out/volcast"
echo "device_python: $("$py" --version), $includes, module _volcast$suffix"
# -fvisibility=hidden as python/CMakeLists.txt builds it (pybind11's own requirement)
printf '%s\n' "$repo"/python/src/*.cpp | xargs -P "$(nproc)" -I{} sh -c \
  'c++ -O2 -DNDEBUG -fPIC -fvisibility=hidden -fvisibility-inlines-hidden -std=c++20 \
     -I"$1/include" -I"$1/src" $2 -c "$3" -o "$4/$(basename "$3").o"' _ "$repo" "$includes" {} "$objects"
# the archives in any order (--start-group), the shared libraries only where needed
c++ -shared -o "$out/volcast/_volcast$suffix" "$objects"/*.o \
  -Wl,--start-group "$archives"/libvolcast_*.a -Wl,--end-group \
  -Wl,--as-needed $(ls "$libs"/*.so* | grep -v -E 'libcudart') -L"$cuda_lib" -lcudart \
  -fopenmp -lpthread -ldl -lrt -Wl,-rpath,"$libs"
cp "$repo"/python/volcast/*.py "$repo"/python/volcast/*.pyi "$repo"/python/volcast/py.typed \
  "$out/volcast/"
echo "device_python: built $out/volcast/_volcast$suffix"
