#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""polyvol's OpenFOAM reader against VTK 9.1's vtkOpenFOAMReader (python3-vtk9).

check CASE...   For each case: `polyvol convert CASE out.vtu`, the .vtu read back with VTK's
                XML reader, against vtkOpenFOAMReader on the case (bench/vtk_openfoam_read.py):
                points, cells, cell types and the sum of every cell field must agree (VTK
                keeps floats, so sums to 1e-6 relative). Exits 1 on a difference.
speed [--n N] [--runs R]
                Writes an N^3-cell hex block case with bench/make_foam_case.py (ASCII and
                binary; fields p and U at time 0.5), then times, side by side in one run,
                R times each in turn: the reader alone (bench/bench_openfoam_read: what
                `convert` reads), `polyvol info --json` (also builds the faces),
                `polyvol convert` to .vtu (also writes) and bench/vtk_openfoam_read.py, under
                /usr/bin/time (wall and CPU seconds, max RSS). Prints the medians.

  /usr/bin/python3 bench/openfoam_compare.py check tests/data/foam_*
  /usr/bin/python3 bench/openfoam_compare.py speed --n 100 --runs 3
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.environ.get("POLYVOL_BUILD", os.path.join(HERE, "..", "build"))
POLYVOL = os.path.join(BUILD, "cli", "polyvol")
READ = os.path.join(BUILD, "bench", "bench_openfoam_read")


def vtk_read(case):
    marker = [f for f in os.listdir(case) if f.endswith(".foam")]
    path = os.path.join(case, marker[0]) if marker else os.path.join(case, "system", "controlDict")
    out = subprocess.run([sys.executable, os.path.join(HERE, "vtk_openfoam_read.py"), path], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def vtu_summary(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    ds = r.GetOutput()
    types = vtk_to_numpy(ds.GetCellTypesArray())
    counts = {str(c): int((types == c).sum()) for c in sorted(set(types.tolist()))}
    cd = ds.GetCellData()
    sums = {cd.GetArrayName(i): vtk_to_numpy(cd.GetArray(i)).astype("float64").sum(axis=0).tolist()
            for i in range(cd.GetNumberOfArrays())}
    return {"points": ds.GetNumberOfPoints(), "cells": ds.GetNumberOfCells(), "vtk_cell_types": counts, "sums": sums}


def close(a, b):
    a = a if isinstance(a, list) else [a]
    b = b if isinstance(b, list) else [b]
    return len(a) == len(b) and all(abs(x - y) <= 1e-6 * max(1.0, abs(x), abs(y)) for x, y in zip(a, b))


def check(cases):
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        for case in cases:
            out = os.path.join(tmp, "out.vtu")
            subprocess.run([POLYVOL, "convert", case, out], check=True, capture_output=True)
            ours, theirs = vtu_summary(out), vtk_read(case)
            problems = [k for k in ("points", "cells", "vtk_cell_types") if ours[k] != theirs[k]]
            for name, s in theirs["sums"].items():
                if name not in ours["sums"] or not close(ours["sums"][name], s):
                    problems.append("sum of " + name)
            print("%-40s %s  cells %d %s  sums %s" % (os.path.basename(os.path.normpath(case)), "ok  " if not problems else
                  "DIFF " + ", ".join(problems), ours["cells"], ours["vtk_cell_types"],
                  {k: v for k, v in ours["sums"].items() if k in theirs["sums"]}))
            bad += bool(problems)
    return 1 if bad else 0


def timed(cmd):
    with tempfile.NamedTemporaryFile("r") as t:
        subprocess.run(["/usr/bin/time", "-f", "%e %U %S %M", "-o", t.name] + cmd, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall, user, system, rss = t.read().split()[-4:]
    return float(wall), int(rss) / 1024.0, float(user) + float(system)


def speed(n, runs):
    base = os.environ.get("TMPDIR", "/tmp")
    work = os.path.join(base, "polyvol_foam_bench_%d" % n)
    for kind in ("ascii", "binary"):
        case = os.path.join(work, kind)
        if not os.path.isdir(case):
            extra = ["--binary"] if kind == "binary" else []
            subprocess.run([sys.executable, os.path.join(HERE, "make_foam_case.py"), case, "--n", str(n), str(n), str(n),
                            "--h", str(1.0 / n)] + extra, check=True)
    vtu = os.path.join(work, "out.vtu")
    rows = []
    for kind in ("ascii", "binary"):
        case = os.path.join(work, kind)
        marker = os.path.join(case, kind + ".foam")
        tools = [("polyvol reader alone", [READ, case]),
                 ("polyvol info --json", [POLYVOL, "info", "--json", case]),
                 ("polyvol convert -> .vtu", [POLYVOL, "convert", case, vtu]),
                 ("VTK vtkOpenFOAMReader", [sys.executable, os.path.join(HERE, "vtk_openfoam_read.py"), marker])]
        results = {name: [] for name, _ in tools}
        for _ in range(runs):
            for name, cmd in tools:  # side by side: each tool once per round
                results[name].append(timed(cmd))
        for name, _ in tools:
            w = statistics.median(r[0] for r in results[name])
            m = statistics.median(r[1] for r in results[name])
            cpu = statistics.median(r[2] for r in results[name])
            rows.append((kind, name, w, cpu, m, [r[0] for r in results[name]]))
    print("%d^3 = %d cells, median of %d runs" % (n, n ** 3, runs))
    print("| case | reader | wall s | CPU s | max RSS MB | wall s of each run |")
    print("| --- | --- | --- | --- | --- | --- |")
    for kind, name, w, cpu, m, all_runs in rows:
        print("| %s | %s | %.2f | %.2f | %.0f | %s |" % (kind, name, w, cpu, m, " ".join("%.2f" % x for x in all_runs)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("check")
    c.add_argument("cases", nargs="+")
    s = sub.add_parser("speed")
    s.add_argument("--n", type=int, default=100)
    s.add_argument("--runs", type=int, default=3)
    a = ap.parse_args()
    if a.cmd == "check":
        sys.exit(check(a.cases))
    speed(a.n, a.runs)


if __name__ == "__main__":
    main()
