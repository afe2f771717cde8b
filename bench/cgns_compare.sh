#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# CGNS to VTK: polyvol convert against the CGNS tools' cgns_to_vtk, side by side in one run.
#
#   bench/cgns_compare.sh [BUILD_DIR] [RUNS]      (defaults: build, 3)
#
# Input: a 60^3-point curvilinear block (bench/make_block_vtk.py) split 5 tetrahedra a
# hexahedron by `polyvol tetrahedralize` (1,026,895 tetrahedra, 216,000 vertices, one
# float64 point field "density"), written as CGNS (HDF5, one TETRA_4 section, a Vertex
# FlowSolution) by polyvol. Then, interleaved (polyvol, cgns_to_vtk, polyvol, ...):
#   polyvol convert mesh.cgns out.vtu          (VTU, binary appended raw)
#   cgns_to_vtk mesh.cgns outdir               (its VTK legacy binary file per zone)
#   polyvol convert mesh.cgns out.vtk          (VTK legacy binary: cgns_to_vtk's output format)
# Wall time and peak RSS of each process from `/usr/bin/time -f "%e %M"`; prints a Markdown
# table of medians, the ratios, and checks that both outputs hold the same mesh.
#
# Needs: cgns-convert (cgns_to_vtk), GNU time (/usr/bin/time), numpy for make_block_vtk.py.
# Work files go to $WORK (default /tmp/cgns-bench), about 300 MB.
set -euo pipefail

BUILD=${1:-build}
RUNS=${2:-3}
HERE=$(cd "$(dirname "$0")" && pwd)
POLYVOL=$(cd "$BUILD" && pwd)/cli/polyvol
PY=/usr/bin/python3
WORK=${WORK:-/tmp/cgns-bench}
N=${N:-60}

[[ -x $POLYVOL ]] || { echo "no $POLYVOL" >&2; exit 1; }
[[ -x /usr/bin/time ]] || { echo "needs GNU time: apt-get install time" >&2; exit 1; }
command -v cgns_to_vtk >/dev/null || { echo "needs cgns_to_vtk (Debian cgns-convert)" >&2; exit 1; }
mkdir -p "$WORK"
cd "$WORK"

echo "polyvol: $POLYVOL"
echo "cgns_to_vtk: $(dpkg-query -W -f='cgns-convert ${Version}' cgns-convert 2>/dev/null || echo '?')"
echo "machine: $(nproc) cores; $(uptime)"

$PY "$HERE/make_block_vtk.py" block.vtk "$N"
"$POLYVOL" tetrahedralize --split 5 block.vtk tets.vtu >/dev/null
"$POLYVOL" convert tets.vtu mesh.cgns >/dev/null
sync

measure() {  # measure OUTFILE CMD...: append "seconds peak_kB" of one run to OUTFILE
  # (wall time from bash's microsecond clock: /usr/bin/time's %e has 10 ms steps, a seventh
  # of polyvol's run; peak RSS from /usr/bin/time)
  local out=$1; shift
  local t0=$EPOCHREALTIME
  /usr/bin/time -f "%M" -o "$WORK/time.tmp" "$@" >/dev/null 2>"$WORK/err.tmp" || {
    echo "failed: $*" >&2; cat "$WORK/err.tmp" >&2; exit 1; }
  local t1=$EPOCHREALTIME
  echo "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }') $(tail -n 1 "$WORK/time.tmp")" >>"$out"
}
median() {  # median of column $2 of file $1
  sort -g -k"$2","$2" "$1" | awk -v c="$2" '{v[NR]=$c} END {
    if (NR % 2) print v[(NR+1)/2]; else print (v[NR/2]+v[NR/2+1])/2 }'
}

rm -f p.txt l.txt c.txt
mkdir -p vtkdir
for ((r = 0; r < RUNS; r++)); do
  rm -f out.vtu out.vtk
  measure p.txt "$POLYVOL" convert mesh.cgns out.vtu
  rm -rf vtkdir/*
  measure c.txt cgns_to_vtk mesh.cgns vtkdir
  measure l.txt "$POLYVOL" convert mesh.cgns out.vtk
done
echo "   polyvol .vtu: $(tr '\n' ';' <p.txt)  polyvol .vtk: $(tr '\n' ';' <l.txt)  cgns_to_vtk: $(tr '\n' ';' <c.txt)" >&2
ct=$(median c.txt 1); cm=$(median c.txt 2)

# The same mesh out of all three: tetrahedra and vertices through polyvol info.
vtk=$(ls vtkdir/*.vtk | head -n 1)
counts() { "$POLYVOL" info --json "$1" | $PY -c 'import json,sys; g=json.load(sys.stdin)["grids"][0]; print(g["cells"].get("tet",0), g["vertices"])'; }
cc=$(counts "$vtk")

echo
echo "CGNS -> VTK, median of $RUNS runs ($(nproc) cores; load after: $(uptime | sed 's/.*load average: //'))"
echo
echo "| polyvol output | polyvol time | cgns_to_vtk time (VTK legacy binary) | cgns_to_vtk / polyvol time (goal >= 3) | polyvol peak RSS | cgns_to_vtk peak RSS | polyvol / cgns_to_vtk memory (goal <= 0.5) | same mesh (tets vertices) |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
for row in "VTU (appended raw)|p.txt|out.vtu" "VTK legacy binary|l.txt|out.vtk"; do
  IFS='|' read -r name file out <<<"$row"
  pt=$(median "$file" 1); pm=$(median "$file" 2)
  pc=$(counts "$out")
  check=ok
  [[ $pc == "$cc" ]] || check="MISMATCH polyvol $pc, cgns_to_vtk $cc"
  awk -v n="$name" -v pt="$pt" -v pm="$pm" -v ct="$ct" -v cm="$cm" -v ck="$check" -v pc="$pc" 'BEGIN {
    printf "| %s | %.3f s | %.3f s | %.2fx | %.0f MB | %.0f MB | %.2f | %s (%s) |\n", n, pt, ct, ct / pt, pm / 1024, cm / 1024, pm / cm, ck, pc }'
done
