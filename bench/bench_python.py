#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The Python module's overhead, against the command line's own figures.

1. Rendering the blunt fin, 500 x 500 with its shipped transfer function: the wall time of
   scene.render() in Python (its median over --repeats calls, GIL release, copying the frame
   into the Image, the stats dict) against the median frame time `polyvol render --frames N
   --json` reports for the same arguments. Target: within 5 %.
2. polyvol.from_vtk of a vtkUnstructuredGrid of about a million tetrahedra (a 60^3-point block
   split 5 a hexahedron: 1,026,895 tetrahedra) with one point field. Target: under 0.2 s.

    PYTHONPATH=build/python python3 bench/bench_python.py --cli build/cli/polyvol
    PYTHONPATH=build/python python3 bench/bench_python.py --only from_vtk --calls 7
"""
import argparse
import json
import os
import statistics
import subprocess
import time

import numpy as np

import polyvol

here = os.path.dirname(os.path.abspath(__file__))
data = os.path.join(here, "..", "examples", "data")
fin = os.path.join(data, "bluntfinxyz.bin") + "+" + os.path.join(data, "bluntfinq.bin")
tf_path = os.path.join(data, "bluntfin_density_tf.json")

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--cli", default="build/cli/polyvol")
ap.add_argument("--repeats", type=int, default=21)
ap.add_argument("--rounds", type=int, default=3, help="alternate CLI and Python this many times; medians over all")
ap.add_argument("--only", choices=["render", "from_vtk"], help="run one of the two measurements")
ap.add_argument("--calls", type=int, default=7, help="from_vtk calls (median over them)")
args = ap.parse_args()

if args.only != "from_vtk":
    scene = polyvol.load(fin)
    tf = polyvol.TransferFunction.read(tf_path)
    scene.render(tf=tf, size=(500, 500))  # warm: renderer set-up, thread pool

    py_wall, py_frame, cli_frame = [], [], []
    for _ in range(args.rounds):
        out = subprocess.run([args.cli, "render", fin, "--tf", tf_path, "--size", "500x500", "--frames", str(args.repeats),
                              "--orbit", "0", "--json"], capture_output=True, text=True, check=True)
        cli_frame += json.loads(out.stdout)["frame_seconds_all"][1:]  # the first frame warms up
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            img = scene.render(tf=tf, size=(500, 500))
            py_wall.append(time.perf_counter() - t0)
            py_frame.append(img.stats["frame_seconds"])

    mw, mf, mc = statistics.median(py_wall), statistics.median(py_frame), statistics.median(cli_frame)
    print(f"blunt fin 500 x 500 colour, {args.rounds} x {args.repeats} frames each:")
    print(f"  CLI median frame time           {1e3 * mc:8.2f} ms")
    print(f"  Python scene.render() wall time {1e3 * mw:8.2f} ms  ({100 * (mw / mc - 1):+.1f}% against the CLI's frame)")
    print(f"  Python's frame (library) time   {1e3 * mf:8.2f} ms  (Python's own overhead {1e3 * (mw - mf):.2f} ms a call)")

if args.only != "render":
    # A million tetrahedra as VTK holds them.
    n = 60
    i, j, k = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    xyz = np.stack([i + 0.1 * np.sin(j), j + 0.1 * np.cos(k), k + 0.05 * i], axis=-1).astype(np.float64)
    block = polyvol.Grid.curvilinear(xyz, fields={"s": np.sin(0.1 * i) * np.cos(0.1 * j) + 0.01 * k})
    tets = polyvol.tetrahedralize(block).grids[0]
    vtk_grid = polyvol.to_vtk(tets)
    times = []
    for _ in range(args.calls):
        t0 = time.perf_counter()
        back = polyvol.from_vtk(vtk_grid)
        times.append(time.perf_counter() - t0)
    print(f"from_vtk of {vtk_grid.GetNumberOfCells():,} tetrahedra, {vtk_grid.GetNumberOfPoints():,} points "
          f"({back.n_faces:,} faces built): median {statistics.median(times):.3f} s (min {min(times):.3f}, max {max(times):.3f})")
