#!/usr/bin/env bash
# Prepares .devtree/run (git-ignored) for bench/device_all_run.sh: the ci build's GPU binaries,
# stripped, with every shared library they need that the GPU machine lacks (xz-packed: OpenVDB alone
# is 57 MB), and the datasets the GPU tests and `volcast bench` read (about 30 MB in all, under the
# device tool's 64 MiB carry). Then: run `bash bench/device_all_run.sh` with carry [".devtree/run"].
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build/ci}
data=${VOLCAST_DATA:-../shared/data}
cmake --build "$build" --target volcast_gpu_tests volcast_cli bench_cuda_render bench_cuda_ooc volcast_ws_client
R=.devtree/run
rm -rf "$R"
mkdir -p "$R/pack/bin" "$R/pack/lib" "$R/data/kan_inr" "$R/data/vtk-data" \
  "$R/data/VolumeRenderingData/OpenSciVis" "$R/sdata"
cp "$build/tests/volcast_gpu_tests" "$build"/bin/{volcast,bench_cuda_render,bench_cuda_ooc,volcast_ws_client} "$R/pack/bin/"
strip "$R"/pack/bin/*
# glibc, libstdc++ and libgcc come from the GPU machine (newer there); everything else travels.
for b in "$R"/pack/bin/*; do ldd "$b"; done | awk '{print $3}' | sort -u |
  grep -v -E 'libc\.so|libm\.so|libpthread|libdl|ld-linux|libstdc|libgcc_s|librt|^$' |
  xargs -I{} cp -L {} "$R/pack/lib/"
cp "$data/kan_inr/nucleon_41x41x41_uint8.raw" "$R/data/kan_inr/"
cp -r "$data"/vtk-data/HeadMRVolume.* "$data/vtk-data/headsq" "$data/vtk-data/carotid.vtk" "$R/data/vtk-data/"
cp "$data"/VolumeRenderingData/OpenSciVis/{bonsai,engine,heptane}.nii.gz "$R/data/VolumeRenderingData/OpenSciVis/"
cp "$data/VolumeRenderingData/Prism/AVM.nii.gz" "$data/MRIcroGL10_OLD/carp.nii.gz" "$R/sdata/"
tar -C "$R/pack" -cf - bin lib | xz -T"$(nproc)" -6 >"$R/pack.tar.xz"
rm -rf "$R/pack"
du -sh "$R"
