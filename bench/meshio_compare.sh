#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# polyvol convert against meshio, side by side in one run on the same machine.
#
#   bench/meshio_compare.sh [BUILD_DIR] [RUNS]      (defaults: build, 3)
#
# Measures read + write of one tetrahedral mesh (60^3-point curvilinear block split
# 5 tetrahedra a hexahedron: 1,026,895 tetrahedra, 216,000 vertices, one float64 point
# field "density") in three formats, each written back in the format and encoding it
# was read in:
#   - VTU binary, zlib: polyvol's default layout (one appended raw section), and the
#     inline base64 layout that meshio itself writes (meshio's reader is quadratic on
#     compressed appended raw data, so it is timed once there, RUNS times on inline);
#   - Gmsh 4.1 binary;
#   - VTK legacy binary (meshio writes the 4.2 layout, as polyvol does).
# Wall time and peak RSS of each whole process come from `/usr/bin/time -f "%e %M"`;
# runs alternate polyvol, meshio, polyvol, ... so both see the same machine load.
# Prints a Markdown table of medians, the ratios meshio/polyvol (time) and
# polyvol/meshio (peak memory), then checks that both outputs hold the same mesh.
#
# Needs: python3-meshio (Debian; run with /usr/bin/python3), GNU time (/usr/bin/time).
# Work files go to $WORK (default /tmp/meshio-bench), about 400 MB.
set -euo pipefail

BUILD=${1:-build}
RUNS=${2:-3}
HERE=$(cd "$(dirname "$0")" && pwd)
POLYVOL=$(cd "$BUILD" && pwd)/cli/polyvol
PY=/usr/bin/python3
WORK=${WORK:-/tmp/meshio-bench}
N=${N:-60}

[[ -x $POLYVOL ]] || { echo "no $POLYVOL" >&2; exit 1; }
[[ -x /usr/bin/time ]] || { echo "needs GNU time: apt-get install time" >&2; exit 1; }
$PY -c 'import meshio' || { echo "needs python3-meshio" >&2; exit 1; }
mkdir -p "$WORK"
cd "$WORK"

echo "polyvol: $POLYVOL ($("$POLYVOL" --version 2>/dev/null || true))"
echo "meshio:  $($PY -c 'import meshio; print(meshio.__version__)'), numpy $($PY -c 'import numpy; print(numpy.__version__)')"
echo "machine: $(nproc) cores; $(uptime)"

# --- inputs -------------------------------------------------------------------------
$PY "$HERE/make_block_vtk.py" block.vtk "$N"
"$POLYVOL" tetrahedralize --split 5 block.vtk tets.vtu >/dev/null
"$POLYVOL" convert --encoding compressed tets.vtu mesh_zlib.vtu >/dev/null
"$POLYVOL" convert --encoding compressed --vtk-inline tets.vtu mesh_zlib_inline.vtu >/dev/null
"$POLYVOL" convert --gmsh-version 41 --encoding binary tets.vtu mesh.msh >/dev/null
"$POLYVOL" convert --encoding binary tets.vtu mesh.vtk >/dev/null
sync

# meshio: read, write with the options matching the input's format and encoding.
cat >meshio_rw.py <<'EOF'
import sys
import meshio
src, dst, fmt = sys.argv[1:4]
m = meshio.read(src)
if fmt == "vtu":
    meshio.write(dst, m, file_format="vtu", binary=True, compression="zlib")
elif fmt == "gmsh":
    meshio.write(dst, m, file_format="gmsh", binary=True)
elif fmt == "vtk":
    meshio.write(dst, m, file_format="vtk42", binary=True)
EOF

# case name | input | output ext | polyvol options | meshio format | meshio runs
CASES=(
  "VTU zlib, appended raw|mesh_zlib.vtu|vtu|--encoding compressed|vtu|1"
  "VTU zlib, inline base64|mesh_zlib_inline.vtu|vtu|--encoding compressed --vtk-inline|vtu|$RUNS"
  "Gmsh 4.1 binary|mesh.msh|msh|--gmsh-version 41 --encoding binary|gmsh|$RUNS"
  "VTK legacy binary|mesh.vtk|vtk|--encoding binary|vtk|$RUNS"
)

# measure OUTFILE CMD...: append "seconds peak_kB" of one run to OUTFILE
measure() {
  local out=$1; shift
  /usr/bin/time -f "%e %M" -o "$WORK/time.tmp" "$@" >/dev/null 2>"$WORK/err.tmp" || {
    echo "failed: $*" >&2; cat "$WORK/err.tmp" >&2; exit 1; }
  tail -n 1 "$WORK/time.tmp" >>"$out"
}

median() {  # median of column $2 of file $1
  sort -g -k"$2","$2" "$1" | awk -v c="$2" '{v[NR]=$c} END {
    if (NR % 2) print v[(NR+1)/2]; else print (v[NR/2]+v[NR/2+1])/2 }'
}

ROWS=()
for c in "${CASES[@]}"; do
  IFS='|' read -r name in ext popts mfmt mruns <<<"$c"
  tag=$(echo "$name" | tr -c 'A-Za-z0-9' '_')
  rm -f "p_$tag.txt" "m_$tag.txt"
  echo "== $name ($in): $RUNS polyvol runs, $mruns meshio runs, interleaved" >&2
  for ((r = 0; r < RUNS; r++)); do
    # shellcheck disable=SC2086
    measure "p_$tag.txt" "$POLYVOL" convert $popts "$in" "out_polyvol.$ext"
    if ((r < mruns)); then
      measure "m_$tag.txt" $PY meshio_rw.py "$in" "out_meshio.$ext" "$mfmt"
    fi
  done
  pt=$(median "p_$tag.txt" 1); pm=$(median "p_$tag.txt" 2)
  mt=$(median "m_$tag.txt" 1); mm=$(median "m_$tag.txt" 2)

  # Same mesh out of both? Tetrahedron and vertex counts through polyvol info, and
  # meshio must read polyvol's output.
  pc=$("$POLYVOL" info --json "out_polyvol.$ext" | $PY -c 'import json,sys; g=json.load(sys.stdin)["grids"][0]; print(g["cells"].get("tet",0), g["vertices"])')
  mc=$("$POLYVOL" info --json "out_meshio.$ext" | $PY -c 'import json,sys; g=json.load(sys.stdin)["grids"][0]; print(g["cells"].get("tet",0), g["vertices"])')
  back=$($PY -c 'import meshio,sys; m=meshio.read(sys.argv[1]); print(sum(len(b.data) for b in m.cells if b.type=="tetra"), len(m.points))' "out_polyvol.$ext" 2>/dev/null | tail -n 1)
  check="ok"
  [[ $pc == "$mc" && $pc == "$back" ]] || check="MISMATCH polyvol $pc, meshio $mc, meshio reading polyvol $back"
  echo "   polyvol: $(tr '\n' ';' <"p_$tag.txt")  meshio: $(tr '\n' ';' <"m_$tag.txt")  counts (tets vertices): $pc / $mc / $back" >&2

  ROWS+=("$(awk -v n="$name" -v pt="$pt" -v pm="$pm" -v mt="$mt" -v mm="$mm" -v r="$RUNS" -v mr="$mruns" -v ck="$check" 'BEGIN {
    printf "| %s | %.2f s | %.2f s%s | %.2fx | %.0f MB | %.0f MB | %.2f | %s |", n, pt, mt, (mr < r ? " (1 run)" : ""), mt / pt, pm / 1024, mm / 1024, pm / mm, ck }')")
done

echo
echo "Read + write, median of $RUNS runs ($(nproc) cores; load after: $(uptime | sed 's/.*load average: //'))"
echo
echo "| format | polyvol time | meshio time | meshio / polyvol time (goal >= 5) | polyvol peak RSS | meshio peak RSS | polyvol / meshio memory (goal <= 0.5) | same mesh |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
printf '%s\n' "${ROWS[@]}"
