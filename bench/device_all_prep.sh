#!/usr/bin/env bash
# Prepares .devtree/run (git-ignored) for bench/device_all_run.sh: the ci build's GPU binaries,
# stripped, with every shared library they need that the GPU machine lacks (xz-packed: OpenVDB alone
# is 57 MB), and all of shared/data for the GPU tests, bench/parity and `volcast bench` (under the device
# tool's 64 MiB carry). Then: run `bash bench/device_all_run.sh` with carry [".devtree/run"].
#
# The CLI comes from the `device` preset's build (FFmpeg and MPI off): with the ci build's CLI,
# libavcodec's codec libraries alone take the pack over 64 MiB. Without build/device the pack has
# no CLI and the run script skips the CLI's steps (parity, bench, latency).
#   bash bench/device_all_prep.sh [BUILD=build/ci] [CLI_BUILD=build/device]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build/ci}
cli_build=${2:-build/device}
data=${VOLCAST_DATA:-../shared/data}
cmake --build "$build" --target volcast_gpu_tests bench_cuda_render bench_cuda_ooc volcast_ws_client \
  bench_cpu_peer_bench
R=.devtree/run
rm -rf "$R"
mkdir -p "$R/pack/bin" "$R/pack/lib"
cp "$build/tests/volcast_gpu_tests" "$build"/bin/{bench_cuda_render,bench_cuda_ooc,volcast_ws_client,bench_cpu_peer_bench} "$R/pack/bin/"
if [ -d "$cli_build" ]; then
  cmake --build "$cli_build" --target volcast_cli
  cp "$cli_build/bin/volcast" "$R/pack/bin/"
  # the static libraries the CLI was linked from: the Python module is linked from them there,
  # for that machine's interpreter (bench/device_python.sh)
  mkdir -p "$R/pack/pylib" && cp "$cli_build"/src/libvolcast_*.a "$R/pack/pylib/"
else
  echo "device_all_prep: no $cli_build (cmake --preset device): the pack has no CLI" >&2
fi
g++ -O2 -std=c++20 -Wall -Wextra -Werror bench/parity/png_psnr.cpp -lpng -o "$R/pack/bin/png_psnr"
# issue 15's strong scaling on the 16 cores: bench_mpi when the build has MPI. OpenMPI itself
# (libmpi and its runtime, mpirun) is the GPU machine's own (DEVICE.md: "OpenMPI libs"); only
# IceT travels. The run script skips the step where that machine has no mpirun.
if [ -x "$build/bin/bench_mpi" ]; then
  cp "$build/bin/bench_mpi" "$R/pack/bin/"
fi
strip "$R"/pack/bin/*
# glibc, libstdc++ and libgcc come from the GPU machine (newer there); everything else travels,
# but OpenMPI's runtime, which must match that machine's mpirun.
mpi_runtime='libmpi\.so|libopen-rte|libopen-pal|libhwloc|libevent|libpmix|libudev|libfabric|libucx|libuc[mpst]'
for b in "$R"/pack/bin/*; do ldd "$b"; done | awk '{print $3}' | sort -u |
  grep -v -E 'libc\.so|libm\.so|libpthread|libdl|ld-linux|libstdc|libgcc_s|librt|^$' |
  grep -v -E "$mpi_runtime" | xargs -I{} cp -L {} "$R/pack/lib/"
# every dataset (32 MB, inside the xz pack: its raw volumes shrink): the GPU tests, the CPU/CUDA
# parity of bench/parity and `volcast bench`
cp -r "$data" "$R/pack/data" && chmod -R u+w "$R/pack/data"
tar -C "$R/pack" -cf - bin lib data $( [ -d "$R/pack/pylib" ] && echo pylib) | xz -T"$(nproc)" -9 >"$R/pack.tar.xz"
rm -rf "$R/pack"
du -sh "$R"
# The device tool carries at most 64 MiB. FFmpeg's codec libraries (the CLI's MP4 writer) and
# OpenMPI took the pack to 67 MB on 2026-12-17 with the datasets carried as files; with them
# inside the xz pack it fits again.
size_kib=$(du -sk "$R" | cut -f1)
if [ "$size_kib" -gt 62000 ]; then
  echo "device_all_prep: $R is ${size_kib} KiB, over the device tool's 64 MiB carry" >&2
  exit 1
fi
