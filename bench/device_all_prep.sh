#!/usr/bin/env bash
# Prepares .devtree/run (git-ignored) for bench/device_all_run.sh: the ci build's GPU binaries,
# stripped, with every shared library they need that the GPU machine lacks (xz-packed: OpenVDB alone
# is 57 MB), and all of shared/data for the GPU tests, bench/parity and `volcast bench` (under the device
# tool's 64 MiB carry). Then: run `bash bench/device_all_run.sh` with carry [".devtree/run"].
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build/ci}
data=${VOLCAST_DATA:-../shared/data}
cmake --build "$build" --target volcast_gpu_tests volcast_cli bench_cuda_render bench_cuda_ooc volcast_ws_client \
  bench_cpu_peer_bench
R=.devtree/run
rm -rf "$R"
mkdir -p "$R/pack/bin" "$R/pack/lib"
cp "$build/tests/volcast_gpu_tests" "$build"/bin/{volcast,bench_cuda_render,bench_cuda_ooc,volcast_ws_client,bench_cpu_peer_bench} "$R/pack/bin/"
g++ -O2 -std=c++20 -Wall -Wextra -Werror bench/parity/png_psnr.cpp -lpng -o "$R/pack/bin/png_psnr"
strip "$R"/pack/bin/*
# glibc, libstdc++ and libgcc come from the GPU machine (newer there); everything else travels.
for b in "$R"/pack/bin/*; do ldd "$b"; done | awk '{print $3}' | sort -u |
  grep -v -E 'libc\.so|libm\.so|libpthread|libdl|ld-linux|libstdc|libgcc_s|librt|^$' |
  xargs -I{} cp -L {} "$R/pack/lib/"
# every dataset (32 MB): the GPU tests, the CPU/CUDA parity of bench/parity and `volcast bench`
cp -r "$data" "$R/data" && chmod -R u+w "$R/data"
tar -C "$R/pack" -cf - bin lib | xz -T"$(nproc)" -6 >"$R/pack.tar.xz"
rm -rf "$R/pack"
du -sh "$R"
# The device tool carries at most 64 MiB. FFmpeg's codec libraries (the CLI's MP4 writer) and
# OpenMPI took the pack to 67 MB on 2026-12-17: build the GPU machine's CLI without them (or
# leave the CLI out, as that day's run did) when this trips.
size_kib=$(du -sk "$R" | cut -f1)
if [ "$size_kib" -gt 62000 ]; then
  echo "device_all_prep: $R is ${size_kib} KiB, over the device tool's 64 MiB carry" >&2
  exit 1
fi
