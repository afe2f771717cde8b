# SPDX-License-Identifier: MIT
"""VTK data objects in and out through numpy (vtk is imported only when these are called).

pyvista's UnstructuredGrid, StructuredGrid and MultiBlock are VTK objects, so they go in as
they are, and ``pyvista.wrap(polyvol.to_vtk(grid))`` wraps what comes out.
"""
from __future__ import annotations

import numpy as np

from . import _core

_VTK_TYPES = {"tet": 10, "hex": 12, "wedge": 13, "pyramid": 14}


def _vtk():
    from vtkmodules.util import numpy_support  # noqa: F401  (lazy: only here)
    import vtkmodules.all as vtk
    return vtk, numpy_support


def _arrays(data, n):
    """Point or cell data as name -> numpy (1 or 3 components; others are left out)."""
    _, ns = _vtk()
    out = {}
    for i in range(data.GetNumberOfArrays()):
        a = data.GetArray(i)
        if a is None or a.GetName() is None:
            continue
        v = ns.vtk_to_numpy(a)
        if v.shape[0] != n or (v.ndim == 2 and v.shape[1] != 3):
            continue
        if v.dtype != np.int32:
            v = v.astype(np.float64, copy=False)
        out[a.GetName()] = v
    return out


def _points(obj):
    _, ns = _vtk()
    pts = obj.GetPoints()
    if pts is None:
        return np.zeros((0, 3))
    return ns.vtk_to_numpy(pts.GetData())


def from_vtk(obj, name: str = "grid"):
    """A polyvol Grid (vtkUnstructuredGrid, vtkStructuredGrid) or Scene (vtkMultiBlockDataSet)
    from a VTK data object, through numpy. Point and cell arrays of 1 or 3 components become
    fields (int32 arrays stay int32, the rest float64). Cells: tetrahedra, hexahedra, wedges,
    pyramids."""
    vtk, ns = _vtk()
    if obj.IsA("vtkMultiBlockDataSet"):
        grids = []
        for b in range(obj.GetNumberOfBlocks()):
            block = obj.GetBlock(b)
            if block is None:
                continue
            meta = obj.GetMetaData(b) if obj.HasMetaData(b) else None
            block_name = meta.Get(vtk.vtkCompositeDataSet.NAME()) if meta is not None and meta.Has(vtk.vtkCompositeDataSet.NAME()) else f"{name}/{b + 1}"
            got = from_vtk(block, block_name)
            grids.extend(got.grids if isinstance(got, _core.Scene) else [got])
        return _core.Scene(grids)
    points = _points(obj)
    n = points.shape[0]
    if obj.IsA("vtkStructuredGrid"):
        ni, nj, nk = obj.GetDimensions()
        ncells = obj.GetNumberOfCells()
        xyz = points.reshape(nk, nj, ni, 3).transpose(2, 1, 0, 3)
        fields = {k: (v.reshape(nk, nj, ni).transpose(2, 1, 0) if v.ndim == 1 else v.reshape(nk, nj, ni, 3).transpose(2, 1, 0, 3))
                  for k, v in _arrays(obj.GetPointData(), n).items()}
        iblank = None
        ghost = obj.GetPointGhostArray()
        if ghost is not None and obj.GetPointData().GetArray("vtkGhostType") is not None:
            hidden = ns.vtk_to_numpy(ghost) & vtk.vtkDataSetAttributes.HIDDENPOINT
            if hidden.any():
                iblank = (hidden == 0).astype(np.int32).reshape(nk, nj, ni).transpose(2, 1, 0)
        fields.pop("vtkGhostType", None)
        g = _core.Grid.curvilinear(xyz, iblank=iblank, fields=fields, name=name)
        del ncells
        return g
    if obj.IsA("vtkUnstructuredGrid"):
        cells = obj.GetCells()
        types = ns.vtk_to_numpy(obj.GetCellTypesArray())
        offsets = ns.vtk_to_numpy(cells.GetOffsetsArray())
        conn = ns.vtk_to_numpy(cells.GetConnectivityArray())
        return _core.Grid._from_vtk_arrays(points, types, offsets, conn,
                                           fields=_arrays(obj.GetPointData(), n),
                                           cell_fields=_arrays(obj.GetCellData(), types.shape[0]), name=name)
    raise _core.Error(f"obj: a vtkUnstructuredGrid, vtkStructuredGrid or vtkMultiBlockDataSet, not {obj.GetClassName()}")


def _add_arrays(data, fields):
    _, ns = _vtk()
    for k, v in fields.items():
        a = ns.numpy_to_vtk(np.ascontiguousarray(v), deep=True)
        a.SetName(k)
        data.AddArray(a)


def to_vtk(obj):
    """A VTK data object of a polyvol Grid (vtkStructuredGrid for a curvilinear block,
    vtkUnstructuredGrid otherwise) or Scene (vtkMultiBlockDataSet, block names = grid names),
    with every field as a point or cell array. Arrays are copied into VTK's."""
    vtk, ns = _vtk()
    if isinstance(obj, _core.Scene):
        mb = vtk.vtkMultiBlockDataSet()
        for i, g in enumerate(obj.grids):
            mb.SetBlock(i, to_vtk(g))
            mb.GetMetaData(i).Set(vtk.vtkCompositeDataSet.NAME(), g.name)
        return mb
    grid = obj
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(grid.points), deep=True))
    vertex = grid.vertex_fields
    if grid.kind == "curvilinear" and grid.n_cells == int(np.prod([d - 1 for d in grid.dims])):
        out = vtk.vtkStructuredGrid()
        out.SetDimensions(*grid.dims)
        out.SetPoints(pts)
        vertex.pop("iblank", None)
    else:
        out = vtk.vtkUnstructuredGrid()
        out.SetPoints(pts)
        types, offsets, conn = grid.vtk_cells()
        conn = conn.astype(np.int64)
        ca = vtk.vtkCellArray()
        ca.SetData(ns.numpy_to_vtk(offsets, deep=True, array_type=vtk.VTK_ID_TYPE),
                   ns.numpy_to_vtk(conn, deep=True, array_type=vtk.VTK_ID_TYPE))
        out.SetCells(ns.numpy_to_vtk(types, deep=True, array_type=vtk.VTK_UNSIGNED_CHAR), ca)
    _add_arrays(out.GetPointData(), vertex)
    _add_arrays(out.GetCellData(), grid.cell_fields)
    return out
