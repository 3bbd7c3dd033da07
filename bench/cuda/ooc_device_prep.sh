#!/usr/bin/env bash
# Run HERE (not on the GPU machine) right before the device call for issue 7: copies this
# worktree, the few datasets the out-of-core GPU tests read and googletest's sources into
# /work/main/.devtree/ooc (git-ignored in main; about 12 MB, under the 64 MiB carry limit).
# Then call the device tool with
#   command: cd .devtree/ooc && bash bench/cuda/ooc_device_run.sh
#   carry:   [".devtree/ooc"]
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
dst=${OOC_DEVTREE:-/work/main/.devtree/ooc}
data=${VOLCAST_SHARED_DATA:-/work/shared/data}
case "$dst" in */.devtree/*|/tmp/*) rm -rf "$dst" ;; *) echo "refusing to replace $dst"; exit 1 ;; esac
mkdir -p "$dst"
# The tree as it is here (tracked and untracked files), without build outputs and git data.
tar -C "$src" --exclude=./build --exclude=./built --exclude=./.git --exclude=./data \
  --exclude=./googletest -cf - . | tar -C "$dst" -xf -
mkdir -p "$dst/data/vtk-data" "$dst/data/kan_inr" "$dst/data/VolumeRenderingData/OpenSciVis"
cp -r "$data/vtk-data/headsq" "$dst/data/vtk-data/"
cp "$data/vtk-data/carotid.vtk" "$dst/data/vtk-data/"
cp "$data/kan_inr/nucleon_41x41x41_uint8.raw" "$dst/data/kan_inr/"
cp "$data/VolumeRenderingData/OpenSciVis/bonsai.nii.gz" "$dst/data/VolumeRenderingData/OpenSciVis/"
if [ -d /usr/src/googletest ]; then cp -r /usr/src/googletest "$dst/googletest"; fi
du -sh "$dst"
echo "ready: run the device tool with: cd .devtree/ooc && bash bench/cuda/ooc_device_run.sh"
