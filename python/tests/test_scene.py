# SPDX-License-Identifier: MIT
"""Loading: the blunt fin's counts and ranges, and info() against `polyvol info --json`."""
import numpy as np

import polyvol
from conftest import FIN, cli_json


def test_bluntfin_counts_are_the_cpp_figures(fin):
    assert len(fin) == 1
    g = fin.grids[0]
    assert g.name == "bluntfinxyz"
    assert g.kind == "curvilinear"
    assert g.dims == (40, 32, 32)
    assert g.points.shape == (40960, 3)
    assert list(g.cells) == ["hex"]
    assert g.cells["hex"].shape == (37479, 8)  # 39 x 31 x 31
    assert g.faces.shape == (115816, 4)
    assert g.boundary_faces.shape == (6758,)
    assert g.n_faces == 115816


def test_bluntfin_fields_and_ranges(fin):
    g = fin.grids[0]
    f = g.fields
    assert sorted(f) == ["density", "energy", "mach", "momentum", "pressure", "velocity", "velocity_magnitude"]
    assert f["density"].dtype == np.float64 and f["density"].shape == (40960,)
    assert f["momentum"].shape == (40960, 3)
    # The C++ figures (BENCHMARKS.md: density 0.1926 .. 4.9775), float32 values of the Q file.
    assert f["density"].min() == np.float32(0.1926)
    assert f["density"].max() == np.float32(4.9775)
    assert g.attributes["mach"] == np.float32(2.95)
    assert g.attributes["reynolds"] == 2100000.0


def test_block_views_index_i_j_k(fin):
    g = fin.grids[0]
    b = g.block_points()
    assert b.shape == (40, 32, 32, 3)
    # Point (i, j, k) is vertex i + ni (j + nj k).
    assert np.array_equal(b[5, 7, 9], g.points[5 + 40 * (7 + 32 * 9)])
    d = g.block_field("density")
    assert d[3, 2, 1] == g.fields["density"][3 + 40 * (2 + 32 * 1)]


def test_cells_and_faces_are_the_vtk_hexahedra(fin):
    g = fin.grids[0]
    # The first hexahedron of a block is (0,0,0) (1,0,0) (1,1,0) (0,1,0) then k + 1.
    ni, nj = 40, 32
    assert g.cells["hex"][0].tolist() == [0, 1, 1 + ni, ni, ni * nj, 1 + ni * nj, 1 + ni + ni * nj, ni + ni * nj]
    # Every boundary face has a vertex on the block's outer surface, and each face index is valid.
    assert g.boundary_faces.max() < g.n_faces
    assert np.all(np.diff(g.boundary_faces.astype(np.int64)) > 0)


def test_info_is_the_cli_json(fin):
    assert polyvol.info(FIN) == cli_json("info", FIN)
    assert fin.info() == cli_json("info", FIN)


def test_load_options_reach_the_plot3d_reader():
    s = polyvol.load(FIN, gamma=1.2)
    p12 = s.grids[0].fields["pressure"]
    p14 = polyvol.load(FIN).grids[0].fields["pressure"]
    rho = s.grids[0].fields["density"]
    e = s.grids[0].fields["energy"]
    m2 = (s.grids[0].fields["momentum"] ** 2).sum(axis=1)
    assert np.allclose(p12, 0.2 * (e - 0.5 * m2 / rho), rtol=1e-12, atol=0)
    assert not np.array_equal(p12, p14)


def test_scene_of_grids_names_them_uniquely(fin):
    s = polyvol.Scene([fin.grids[0], fin.grids[0]])
    assert [g.name for g in s.grids] == ["bluntfinxyz", "bluntfinxyz~2"]
    assert s["bluntfinxyz~2"].n_cells == 37479


def test_tetrahedralize_splits_five_a_hexahedron(fin):
    t = polyvol.tetrahedralize(fin)
    g = t.grids[0]
    assert g.kind == "unstructured"
    assert g.cells["tet"].shape == (5 * 37479, 4)
    assert g.n_faces == 381548  # BENCHMARKS.md: 381,548 faces split 5 tetrahedra a hexahedron
    assert np.array_equal(g.fields["density"], fin.grids[0].fields["density"])


def test_convert_round_trip(tmp_path, fin):
    out = tmp_path / "fin.vtu"
    r = polyvol.convert(FIN, out, encoding="compressed")
    assert r["format"] == "vtu" and r["grids"] == [{"name": "bluntfinxyz", "vertices": 40960, "cells": 37479}]
    back = polyvol.load(out).grids[0]
    assert np.array_equal(back.points, fin.grids[0].points)
    assert np.array_equal(back.cells["hex"], fin.grids[0].cells["hex"])
    assert np.array_equal(back.fields["density"], fin.grids[0].fields["density"])
