#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# Two polyvol builds side by side on the same conversions, runs alternating (A, B, A, ...),
# so both see the same machine load: for measuring a change to the convert path.
#
#   bench/convert_ab.sh POLYVOL_A POLYVOL_B [RUNS]      (RUNS default 5)
#
# Inputs (made with POLYVOL_A and bench/make_block_vtk.py in $WORK, default /tmp/convert-ab):
#   - the meshio benchmark's mesh (bench/meshio_compare.sh): 60^3 points split into 1,026,895
#     tetrahedra, one float64 point field, as VTU zlib, Gmsh 4.1 binary and VTK legacy binary;
#   - a 120^3-point curvilinear block (119^3 = 1,685,159 hexahedra) as VTK legacy
#     STRUCTURED_GRID and as PLOT3D, each written to VTU.
# Prints the median wall time (s) and peak RSS (MB) of each, from GNU time, and B / A.
set -euo pipefail
A=$(realpath "$1"); B=$(realpath "$2"); RUNS=${3:-5}
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=${WORK:-/tmp/convert-ab}
mkdir -p "$WORK" && cd "$WORK"
[[ -f mesh.vtk ]] || {
  /usr/bin/python3 "$HERE/make_block_vtk.py" block.vtk 60
  "$A" tetrahedralize --split 5 block.vtk tets.vtu >/dev/null
  "$A" convert --encoding compressed tets.vtu mesh_zlib.vtu >/dev/null
  "$A" convert --gmsh-version 41 --encoding binary tets.vtu mesh.msh >/dev/null
  "$A" convert --encoding binary tets.vtu mesh.vtk >/dev/null
}
[[ -f big.xyz ]] || {
  /usr/bin/python3 "$HERE/make_block_vtk.py" big.vtk 120
  "$A" convert big.vtk big.xyz >/dev/null
}
cases=(
  "VTU zlib (1M tets)|mesh_zlib.vtu out.vtu --encoding compressed"
  "Gmsh 4.1 binary (1M tets)|mesh.msh out.msh"
  "VTK legacy binary (1M tets)|mesh.vtk out.vtk"
  "VTK legacy structured to VTU (1.7M hexes)|big.vtk out_s.vtu"
  "PLOT3D to VTU (1.7M hexes)|big.xyz out_p.vtu"
)
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "machine: $(nproc) cores; $(uptime)"
echo "| conversion | A time | B time | B/A time | A peak MB | B peak MB | B/A memory |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
for c in "${cases[@]}"; do
  name=${c%%|*}; args=${c#*|}
  : >a.t; : >b.t
  for ((i = 0; i < RUNS; i++)); do
    for who in a b; do
      bin=$A; [[ $who == b ]] && bin=$B
      # shellcheck disable=SC2086
      /usr/bin/time -f "%e %M" -o t.out "$bin" convert $args >/dev/null 2>&1
      cat t.out >>"$who.t"
    done
  done
  at=$(awk '{print $1}' a.t | median); bt=$(awk '{print $1}' b.t | median)
  am=$(awk '{print $2}' a.t | median); bm=$(awk '{print $2}' b.t | median)
  awk -v n="$name" -v at="$at" -v bt="$bt" -v am="$am" -v bm="$bm" 'BEGIN {
    printf "| %s | %.2f s | %.2f s | %.2f | %.0f | %.0f | %.2f |\n", n, at, bt, bt / at, am / 1024, bm / 1024, bm / am }'
done
