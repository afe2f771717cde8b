#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Reads an OpenFOAM case with VTK's vtkOpenFOAMReader (python3-vtk9): the internal mesh and
the cell fields of one time (the latest unless given), no patches, no cell-to-point
interpolation (polyvol reads neither). Prints one JSON line: cells, points, cell types, the
sum of each field (vectors: per component) and the seconds spent in Update().

  bench/vtk_openfoam_read.py CASE/case.foam [TIME]
"""
import json
import sys
import time

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def main():
    r = vtk.vtkOpenFOAMReader()
    r.SetFileName(sys.argv[1])
    r.UpdateInformation()
    r.SetCreateCellToPoint(0)
    r.DisableAllPatchArrays()
    r.SetPatchArrayStatus("internalMesh", 1)
    r.EnableAllCellArrays()
    r.SetDecomposePolyhedra(0)  # polyhedra stay polyhedra, as polyvol keeps them
    times = r.GetTimeValues()
    values = [times.GetValue(i) for i in range(times.GetNumberOfTuples())] if times else []
    t = float(sys.argv[2]) if len(sys.argv) > 2 else (values[-1] if values else 0.0)
    start = time.perf_counter()
    r.UpdateTimeStep(t)
    r.Update()
    seconds = time.perf_counter() - start
    out = r.GetOutput()
    it = out.NewIterator()
    it.InitTraversal()
    ds = it.GetCurrentDataObject()
    types = vtk_to_numpy(ds.GetCellTypesArray()) if hasattr(ds, "GetCellTypesArray") else None
    counts = {}
    if types is not None:
        for code in sorted(set(types.tolist())):
            counts[str(code)] = int((types == code).sum())
    sums = {}
    cd = ds.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        a = vtk_to_numpy(cd.GetArray(i)).astype("float64")
        sums[cd.GetArrayName(i)] = a.sum(axis=0).tolist()
    print(json.dumps({"time": t, "points": ds.GetNumberOfPoints(), "cells": ds.GetNumberOfCells(),
                      "vtk_cell_types": counts, "sums": sums, "update_seconds": seconds}))


if __name__ == "__main__":
    main()
