# Sourced by the device scripts on the GPU machine (run from the tree's root): $OUT for the logs,
# the CUDA libraries, the datasets under ./data, and log() for the summary.
OUT=${OUT:-/tmp/out}
mkdir -p "$OUT"
export LD_LIBRARY_PATH=/usr/local/cuda/lib64:/usr/local/cuda/lib:${LD_LIBRARY_PATH:-}
export VOLCAST_DATA_DIR=$PWD/data
log() { echo "== $*" | tee -a "$OUT/summary.log"; }
