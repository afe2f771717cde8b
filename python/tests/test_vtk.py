# SPDX-License-Identifier: MIT
"""VTK data objects: round trips preserve points, cells and fields exactly."""
import os

import numpy as np

import polyvol
from conftest import DATA


def same(a, b):
    assert a.name == b.name and a.kind == b.kind and a.dims == b.dims
    assert np.array_equal(a.points, b.points)
    assert a.cells.keys() == b.cells.keys()
    for k in a.cells:
        assert np.array_equal(a.cells[k], b.cells[k])
    for fa, fb in ((a.vertex_fields, b.vertex_fields), (a.cell_fields, b.cell_fields)):
        assert fa.keys() == fb.keys()
        for k in fa:
            assert fa[k].dtype == fb[k].dtype and np.array_equal(fa[k], fb[k])


def test_structured_block_round_trip(fin):
    v = polyvol.to_vtk(fin.grids[0])
    assert v.GetClassName() == "vtkStructuredGrid" and v.GetDimensions() == (40, 32, 32)
    same(polyvol.from_vtk(v, name="bluntfinxyz"), fin.grids[0])


def test_unstructured_round_trip_with_cell_fields(fin):
    t = polyvol.tetrahedralize(fin).grids[0]
    v = polyvol.to_vtk(t)
    assert v.GetClassName() == "vtkUnstructuredGrid" and v.GetNumberOfCells() == 187395
    same(polyvol.from_vtk(v, name=t.name), t)
    pts = np.vstack([np.eye(4, 3), np.eye(4, 3)[:3] + 3, [[3, 3, 4], [4, 3, 4], [3, 4, 4]]])
    mixed = polyvol.Grid.from_arrays(pts, {"wedge": [[4, 5, 6, 7, 8, 9]], "tet": [[0, 1, 2, 3]]},
                                     cell_fields={"c": np.array([1.5, 2.5]), "n": np.array([7, 8], dtype=np.int32)},
                                     fields={"v": np.arange(30.0).reshape(10, 3)})
    back = polyvol.from_vtk(polyvol.to_vtk(mixed))
    same(back, mixed)
    assert back.vtk_cells()[0].tolist() == [13, 10]  # cell order kept, not grouped by type


def test_multiblock_round_trip():
    s = polyvol.load(os.path.join(DATA, "multi-bin.xyz") + "+" + os.path.join(DATA, "multi-bin.q"))
    v = polyvol.to_vtk(s)
    assert v.GetClassName() == "vtkMultiBlockDataSet" and v.GetNumberOfBlocks() == len(s) == 2
    back = polyvol.from_vtk(v)
    assert isinstance(back, polyvol.Scene) and len(back) == 2
    for a, b in zip(back.grids, s.grids):
        same(a, b)


def test_from_vtk_refuses_other_objects():
    import vtkmodules.all as vtk
    try:
        polyvol.from_vtk(vtk.vtkPolyData())
    except polyvol.Error as e:
        assert str(e) == "obj: a vtkUnstructuredGrid, vtkStructuredGrid or vtkMultiBlockDataSet, not vtkPolyData"
    else:
        raise AssertionError("no error")
