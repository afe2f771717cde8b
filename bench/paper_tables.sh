#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The paper's Tables 1 and 2 and the run-time-against-error sweep, measured with `polyvol bench`.
#   bench/paper_tables.sh [BUILD_DIR] [OUT_DIR]
# Writes OUT_DIR/{fin,fin_noskip,tets,overlap}.{md,json} (one row per strategy at its Table 1
# parameter), OUT_DIR/sweep.{csv,md,svg,png} (every strategy over a range of parameters, frame
# time against error) and OUT_DIR/sweep_decimation.svg (faces removed against error).
# Frame times are medians of 9 colour frames (500 x 500, view 30,20); errors are the paper's
# x-ray metric, 16 views x 2 ramps at 500 x 500. Run it on a quiet machine: the rows of one
# table are measured in one run, so their speed-ups are ratios taken side by side.
set -euo pipefail
build=${1:-build}
out=${2:-bench-out}
mkdir -p "$out"
polyvol="$build/cli/polyvol"
data=$(dirname "$0")/../examples/data
fin="$data/bluntfinxyz.bin+$data/bluntfinq.bin"
two="$data/multi-bin.xyz+$data/multi-bin.q"
tf="$data/bluntfin_density_tf.json"
# Each strategy at the parameter that puts the blunt fin near 60% (Table 1's 45-62%); tf
# thinned to the opacity edges of the free stream and the rising part (5 of its 10 values).
table="uniform-range:8,uniform-histogram:4,curvature:6,features:4,tf,local:0.0065,features+linear:8"
common=(--tf "$tf" --tf-use 2,5,6,7,8 --frames 9)
"$polyvol" bench "$fin" --strategies "$table" "${common[@]}" --markdown "$out/fin.md" --json >"$out/fin.json"
"$polyvol" bench "$fin" --strategies "$table" "${common[@]}" --no-skip-empty --markdown "$out/fin_noskip.md" \
  --json >"$out/fin_noskip.json"
"$polyvol" bench "$fin" --tetrahedra --strategies "$table" "${common[@]}" --markdown "$out/tets.md" --json >"$out/tets.json"
"$polyvol" bench "$two" --strategies "$table" "${common[@]}" --markdown "$out/overlap.md" --json >"$out/overlap.json"
sweep=uniform-range,uniform-histogram,curvature,features,tf,local,features+linear,curvature+linear,auto
"$polyvol" bench "$fin" --tf "$tf" --strategies "$sweep" --buckets 2,3,4,5,6,8,10,12,16 \
  --tolerances 0.002,0.003,0.005,0.0065,0.0075,0.01 --frames 7 --csv "$out/sweep.csv" --markdown "$out/sweep.md" \
  --plot "$out/sweep.svg" --plot "$out/sweep.png" --decimation-plot "$out/sweep_decimation.svg" >/dev/null
echo "wrote $out"
