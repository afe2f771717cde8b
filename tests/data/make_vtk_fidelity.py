#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes the VTK-written fixtures of test_format_vtk_fidelity with python3-vtk9 (VTK 9.1):
two tetrahedra over five points with arrays of every shape VTK holds (1, 2, 3, 6 and 9
components, integer and real, per point and per cell), global ids, FieldData of numbers and
strings, and a 3x3x2 structured grid with vtkGhostType hidden cells and points. Run it from
this directory: /usr/bin/python3 make_vtk_fidelity.py"""
import numpy as np
import vtk
from vtk.util import numpy_support as ns


def array(values, name, vtk_type=None):
    a = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=True, array_type=vtk_type)
    a.SetName(name)
    return a


def field_data(ds):
    info = vtk.vtkStringArray()
    info.SetName("info")
    for s in ("made by VTK 9.1", "two tets"):
        info.InsertNextValue(s)
    ds.GetFieldData().AddArray(info)
    ds.GetFieldData().AddArray(array(np.array([0.5, 1.5, 2.5]), "times"))
    ds.GetFieldData().AddArray(array(np.array([7], dtype=np.int32), "CYCLE"))


def tets():
    pts = vtk.vtkPoints()
    for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]:
        pts.InsertNextPoint(p)
    ug = vtk.vtkUnstructuredGrid()
    ug.SetPoints(pts)
    ug.InsertNextCell(vtk.VTK_TETRA, 4, [0, 1, 2, 3])
    ug.InsertNextCell(vtk.VTK_TETRA, 4, [1, 2, 3, 4])
    pd, cd = ug.GetPointData(), ug.GetCellData()
    pd.AddArray(array(np.arange(5) * 0.5 + 0.25, "density"))
    pd.AddArray(array(np.arange(10, dtype=float).reshape(5, 2) - 3.0, "uv"))
    pd.AddArray(array(np.arange(15, dtype=float).reshape(5, 3) * 0.5, "velocity"))
    pd.AddArray(array(np.arange(30, dtype=float).reshape(5, 6) + 0.5, "strain"))
    pd.AddArray(array(np.arange(45, dtype=float).reshape(5, 9) * 2.0, "stress"))
    pd.AddArray(array(np.array([3, -1, 4, 1, -5], dtype=np.int32), "label"))
    gid = vtk.vtkIdTypeArray()
    gid.SetName("gids")
    for i in range(5):
        gid.InsertNextValue(100 + i)
    pd.SetGlobalIds(gid)
    bits = vtk.vtkBitArray()  # no field holds bits: named as not read
    bits.SetName("visible")
    for b in (1, 0, 1, 1, 0):
        bits.InsertNextValue(b)
    pd.AddArray(bits)
    cd.AddArray(array(np.array([[1, 2], [3, 4]], dtype=np.int32), "pair"))
    cd.AddArray(array(np.arange(18, dtype=float).reshape(2, 9) - 8.0, "cell_stress"))
    field_data(ug)
    return ug


ug = tets()
w = vtk.vtkXMLUnstructuredGridWriter()  # appended, zlib-compressed: VTK's default
w.SetInputData(ug)
w.SetFileName("vtk91_arrays.vtu")
w.Write()
for mode in ("ascii", "binary"):
    w = vtk.vtkUnstructuredGridWriter()
    w.SetInputData(ug)
    w.SetFileName(f"vtk91_arrays_{mode}.vtk")
    if mode == "binary":
        w.SetFileTypeToBinary()
    w.Write()


def block(ni, nj, nk):
    pts = vtk.vtkPoints()
    for k in range(nk):
        for j in range(nj):
            for i in range(ni):
                pts.InsertNextPoint(i, j, 0.5 * k)
    sg = vtk.vtkStructuredGrid()
    sg.SetDimensions(ni, nj, nk)
    sg.SetPoints(pts)
    sg.GetPointData().AddArray(array(np.arange(ni * nj * nk) * 1.0, "p"))
    sg.GetCellData().AddArray(array(np.arange((ni - 1) * (nj - 1) * (nk - 1)) * 10.0, "c"))
    return sg


# vtkGhostType: a hidden cell (HIDDENCELL 32) and a duplicate one (DUPLICATECELL 1) of a
# 3x3x2 block; a hidden corner point (HIDDENPOINT 2) of a 3x3x3 block; a hidden tetrahedron.
sg = block(3, 3, 2)
sg.BlankCell(2)
sg.GetCellGhostArray().SetValue(3, 1)
w = vtk.vtkXMLStructuredGridWriter()
w.SetInputData(sg)
w.SetFileName("ghost_hidden_cell.vts")
w.Write()
sg = block(3, 3, 3)
sg.BlankPoint(0)
w = vtk.vtkXMLStructuredGridWriter()
w.SetInputData(sg)
w.SetFileName("ghost_hidden_point.vts")
w.Write()
w = vtk.vtkStructuredGridWriter()
w.SetInputData(sg)
w.SetFileName("ghost_hidden_point.vtk")
w.Write()
ug = tets()
ug.AllocateCellGhostArray()
ug.GetCellGhostArray().SetValue(0, 32)
w = vtk.vtkXMLUnstructuredGridWriter()
w.SetInputData(ug)
w.SetFileName("ghost_hidden_tet.vtu")
w.Write()
