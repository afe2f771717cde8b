#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# What the files-from-the-wild change costs (issue 18, part C), two builds side by side, runs
# alternating (A, B, A, ...) as in convert_ab.sh:
#
#   bench/wild_ab.sh POLYVOL_A POLYVOL_B [RUNS]      (RUNS default 5)
#
# - boundary surfaces (.obj) of the 60^3-point block (59^3 hexahedra, VTK STRUCTURED_GRID)
#   and of its 1,026,895-tetrahedron split (VTU): B merges coincident points first;
# - the tetrahedra as VTK legacy binary, as VTK writes them, read and written to VTU: A and
#   B on the same file, all tetrahedra (read in bulk) and with one hexahedron more (cell by
#   cell: the loop where B looks for cells below volume);
# - then B alone: the same file with its boundary triangles in the same CELLS list
#   (written by VTK: vtkGeometryFilter + vtkAppendFilter), against the file without them.
# Inputs in $WORK (default /tmp/wild-ab), made with POLYVOL_A and python3-vtk.
set -euo pipefail
A=$(realpath "$1"); B=$(realpath "$2"); RUNS=${3:-5}
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=${WORK:-/tmp/wild-ab}
mkdir -p "$WORK" && cd "$WORK"
[[ -f tets.vtu ]] || {
  /usr/bin/python3 "$HERE/make_block_vtk.py" block.vtk 60
  "$A" tetrahedralize --split 5 block.vtk tets.vtu >/dev/null
}
[[ -f tets_hex.vtk ]] || /usr/bin/python3 - <<'PY'
import vtk
r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName("tets.vtu"); r.Update()
tets = r.GetOutput()
# A cell-type mix VTK writes as one CELLS list: the tetrahedra, then their boundary triangles.
g = vtk.vtkGeometryFilter(); g.SetInputData(tets); g.Update()
a = vtk.vtkAppendFilter(); a.AddInputData(tets); a.AddInputData(g.GetOutput()); a.MergePointsOn(); a.Update()
# One hexahedron more makes the cell list mixed without cells below volume: the cell-by-cell loop.
h = vtk.vtkUnstructuredGrid(); pts = vtk.vtkPoints()
for p in [(2, 0, 0), (3, 0, 0), (3, 1, 0), (2, 1, 0), (2, 0, 1), (3, 0, 1), (3, 1, 1), (2, 1, 1)]: pts.InsertNextPoint(p)
h.SetPoints(pts); ids = vtk.vtkIdList()
for k in range(8): ids.InsertNextId(k)
h.InsertNextCell(vtk.VTK_HEXAHEDRON, ids)
b = vtk.vtkAppendFilter(); b.AddInputData(tets); b.AddInputData(h); b.Update()
for name, data in (("tets.vtk", tets), ("mixed.vtk", a.GetOutput()), ("tets_hex.vtk", b.GetOutput())):
    w = vtk.vtkUnstructuredGridWriter(); w.SetFileName(name); w.SetFileTypeToBinary(); w.SetInputData(data)
    w.SetFileVersion(42); w.Write()
print("mixed.vtk:", a.GetOutput().GetNumberOfCells() - tets.GetNumberOfCells(), "triangles beside",
      tets.GetNumberOfCells(), "tetrahedra")
PY
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
run() {  # run LABEL BIN_X BIN_Y ARGS_X ARGS_Y: alternating, medians side by side
  local name=$1 x=$2 y=$3 ax=$4 ay=$5
  : >x.t; : >y.t
  for ((i = 0; i < RUNS; i++)); do
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %M" -o t.out "$x" convert $ax >/dev/null 2>&1; cat t.out >>x.t
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %M" -o t.out "$y" convert $ay >/dev/null 2>&1; cat t.out >>y.t
  done
  local xt yt xm ym
  xt=$(awk '{print $1}' x.t | median); yt=$(awk '{print $1}' y.t | median)
  xm=$(awk '{print $2}' x.t | median); ym=$(awk '{print $2}' y.t | median)
  awk -v n="$name" -v at="$xt" -v bt="$yt" -v am="$xm" -v bm="$ym" 'BEGIN {
    printf "| %s | %.2f s | %.2f s | %.2f | %.0f | %.0f |\n", n, at, bt, bt / at, am / 1024, bm / 1024 }'
}
echo "machine: $(nproc) cores; $(uptime)"
echo "| conversion | first | second | second/first time | first peak MB | second peak MB |"
echo "| --- | --- | --- | --- | --- | --- |"
run "block (205,379 hexes) to .obj, A / B" "$A" "$B" "block.vtk out_a.obj" "block.vtk out_b.obj"
run "1M tets VTU to .obj, A / B" "$A" "$B" "tets.vtu out_a.obj" "tets.vtu out_b.obj"
run "1M tets VTK legacy (VTK's) to VTU, A / B" "$A" "$B" "tets.vtk out_a.vtu" "tets.vtk out_b.vtu"
run "1M tets and 1 hex VTK legacy (cell by cell) to VTU, A / B" "$A" "$B" "tets_hex.vtk out_a.vtu" "tets_hex.vtk out_b.vtu"
run "B: 1M tets, without / with its boundary triangles, to VTU" "$B" "$B" "tets.vtk out_a.vtu" "mixed.vtk out_b.vtu"
