#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A pyvista-style round trip: polyvol grid -> VTK data object -> polyvol grid, exact.
VTK (python3-vtk9) is imported by polyvol only inside to_vtk / from_vtk; a pyvista mesh is a
VTK object, so `polyvol.from_vtk(pv_mesh)` and `pyvista.wrap(polyvol.to_vtk(grid))` work alike.

    PYTHONPATH=build/python python3 examples/python/vtk_roundtrip.py [OUT_DIR]
"""
import os
import sys

import numpy as np

import polyvol

here = os.path.dirname(os.path.abspath(__file__))
data = os.environ.get("POLYVOL_DATA", os.path.join(here, "..", "data"))
out_dir = sys.argv[1] if len(sys.argv) > 1 else "out"
os.makedirs(out_dir, exist_ok=True)

scene = polyvol.load(os.path.join(data, "bluntfinxyz.bin") + "+" + os.path.join(data, "bluntfinq.bin"))
tets = polyvol.tetrahedralize(scene).grids[0]

vtk_grid = polyvol.to_vtk(tets)  # a vtkUnstructuredGrid
print(f"to_vtk: {vtk_grid.GetClassName()}, {vtk_grid.GetNumberOfPoints()} points, {vtk_grid.GetNumberOfCells()} cells, "
      f"{vtk_grid.GetPointData().GetNumberOfArrays()} point arrays")

# Work on it with VTK: the cell volumes through vtkCellSizeFilter.
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

sizes = vtkCellSizeFilter()
sizes.SetInputData(vtk_grid)
sizes.Update()
volume = vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray("Volume"))
print(f"VTK: total volume {volume.sum():.4f} (polyvol info: {scene.info()['grids'][0]['cell_volumes']['total']:.4f})")

back = polyvol.from_vtk(sizes.GetOutput(), name=tets.name)  # comes back with the cell field "Volume"
assert np.array_equal(back.points, tets.points)
assert np.array_equal(back.cells["tet"], tets.cells["tet"])
for name, values in tets.fields.items():
    assert np.array_equal(back.fields[name], values), name
print(f"from_vtk: {back}, fields {sorted(back.fields)}: points, cells and fields equal")

img = polyvol.Scene([back]).render(tf=os.path.join(data, "bluntfin_density_tf.json"), size=(300, 300))
img.save(os.path.join(out_dir, "bluntfin_from_vtk.png"))
print(f"rendered {img.stats['faces_drawn']} faces to {os.path.join(out_dir, 'bluntfin_from_vtk.png')}")
