#!/usr/bin/env bash
# CPU against CUDA, image by image, on every volume of shared/data (datasets.txt) in every mode
# (dvr shaded, dvr unshaded, mip, iso), through the CLI as a user runs it: 16-bit linear PNGs,
# compared by png_psnr (goal: PSNR >= 50 dB). Runs on the GPU machine from bench/device_all_run.sh.
# usage: parity_all.sh BIN_DIR DATA_DIR OUT_DIR   (BIN_DIR holds volcast and png_psnr)
set -u
bin=$1 data=$2 out=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
work=/tmp/parity
mkdir -p "$out" "$work"
table="$out/parity.tsv"
printf 'dataset\tmode\tpsnr_db\tmax_abs\tmean_abs\tcpu_rc\tcuda_rc\n' >"$table"

modes=("dvr" "dvr --no-shading" "mip" "iso")
render() { # backend name mode-index file flags...
  local backend=$1 name=$2 m=$3 file=$4
  shift 4
  # shellcheck disable=SC2086
  timeout 60 "$bin/volcast" render "$file" "$@" --mode ${modes[$m]} --size 512x512 --bits 16 \
    --backend "$backend" -o "$work/$name.$m.$backend.png" >"$work/$name.$m.$backend.log" 2>&1
  echo $? >"$work/$name.$m.$backend.rc"
}

run_all() { # backend
  grep -v '^#' "$here/datasets.txt" | while read -r name path flags; do
    for m in "${!modes[@]}"; do
      # shellcheck disable=SC2086
      render "$1" "$name" "$m" "$data/$path" $flags
    done
  done
}
run_all cpu &
run_all cuda
wait

fails=0
while read -r name path flags; do
  [[ $name == \#* ]] && continue
  for m in "${!modes[@]}"; do
    base="$work/$name.$m"
    rc_cpu=$(cat "$base.cpu.rc") rc_cuda=$(cat "$base.cuda.rc")
    cmp="- - -"
    if [ "$rc_cpu" = 0 ] && [ "$rc_cuda" = 0 ]; then
      cmp=$("$bin/png_psnr" "$base.cpu.png" "$base.cuda.png" 2>&1) || cmp="err err err"
    fi
    read -r psnr maxd meand <<<"$cmp"
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "${modes[$m]// /_}" "$psnr" "$maxd" "$meand" \
      "$rc_cpu" "$rc_cuda" >>"$table"
    ok=$(awk -v p="$psnr" 'BEGIN { print (p + 0 >= 50) ? 1 : 0 }')
    if [ "$ok" != 1 ] || [ "$rc_cpu" != "$rc_cuda" ]; then
      fails=$((fails + 1))
      # keep the evidence of a failure (logs always, images for the first few)
      cp "$base".*.log "$out/" 2>/dev/null
      [ "$fails" -le 6 ] && cp "$base".*.png "$out/" 2>/dev/null
    fi
  done
done <"$here/datasets.txt"
column -t "$table"
echo "parity: $fails case(s) below 50 dB or with differing exit codes"
