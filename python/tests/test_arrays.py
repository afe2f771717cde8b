# SPDX-License-Identifier: MIT
"""Zero-copy views, writes that show in the next render, and checked arguments."""
import numpy as np
import pytest

import polyvol
from conftest import FIN, TF, run_cli


def test_views_are_zero_copy_over_the_library_memory(fin):
    g = fin.grids[0]
    p = g.points
    assert isinstance(p.base, polyvol.Grid)
    assert p.__array_interface__["data"][0] == g.points.__array_interface__["data"][0]
    assert not p.flags.writeable and not g.cells["hex"].flags.writeable and not g.faces.flags.writeable
    assert g.cells["hex"].__array_interface__["data"][0] == g.cells["hex"].__array_interface__["data"][0]
    d = g.fields["density"]
    assert d.flags.writeable and isinstance(d.base, polyvol.Grid)
    assert g.block_points().__array_interface__["data"][0] == p.__array_interface__["data"][0]
    lv = fin.decimate("features", buckets=4)
    assert isinstance(lv.masks[0].base, polyvol.Level) and not lv.masks[0].flags.writeable
    img = fin.render(xray=(0.5, 3), size=(16, 16))
    assert isinstance(img.base, polyvol.ImageBuffer)
    del fin, g
    assert p.shape == (40960, 3) and float(p[0, 0]) == float(p[0, 0])  # the view keeps its scene alive


def test_a_write_through_a_field_view_shows_in_the_next_render():
    s = polyvol.load(FIN)
    g = s.grids[0]
    tf = polyvol.TransferFunction.read(TF)
    tf_p = polyvol.TransferFunction.from_json(tf.to_json())
    tf_p.field = "pressure"
    want = s.render(tf=tf_p, size=(120, 100))           # the pressure field through density's map
    before = s.render(tf=tf, size=(120, 100))
    g.fields["density"][:] = g.fields["pressure"]       # in place, through the view
    after = s.render(tf=tf, size=(120, 100))
    assert not np.array_equal(before, after)
    assert np.array_equal(after, want)
    lv = s.decimate("uniform-range", buckets=4)          # the decimation sees it too
    assert lv.report()["range"] == s.decimate("uniform-range", buckets=4, field="pressure").report()["range"]


def test_from_arrays_builds_a_tetrahedral_grid():
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], dtype=np.float64)
    tets = np.array([[0, 1, 2, 3], [1, 2, 3, 4]], dtype=np.int64)
    g = polyvol.Grid.from_arrays(pts, tets, {"s": np.arange(5.0), "flag": np.arange(2, dtype=np.int32)})
    assert g.n_faces == 7 and g.boundary_faces.shape == (6,)
    assert np.array_equal(g.cells["tet"], tets)
    assert list(g.vertex_fields) == ["s"] and list(g.cell_fields) == ["flag"]
    mixed = polyvol.Grid.from_arrays(np.vstack([pts, pts + 5, pts[:3] + 9]),
                                     {"tet": tets, "pyramid": [[5, 6, 7, 8, 9]]})
    assert mixed.cells["tet"].shape == (2, 4) and mixed.cells["pyramid"].tolist() == [[5, 6, 7, 8, 9]]
    assert mixed.faces.shape == (12, 4) and mixed.faces[-1, 3] == 0xFFFFFFFF


def test_curvilinear_from_arrays_equals_the_loaded_block(fin):
    g = fin.grids[0]
    c = polyvol.Grid.curvilinear(g.block_points(), fields={"density": g.block_field("density")})
    assert c.dims == (40, 32, 32) and c.n_faces == 115816
    assert np.array_equal(c.points, g.points) and np.array_equal(c.fields["density"], g.fields["density"])
    ib = np.ones((40, 32, 32), dtype=np.int32)
    ib[10, 10, 10] = 0
    h = polyvol.Grid.curvilinear(g.block_points(), iblank=ib)
    assert h.n_cells == 37479 - 8


@pytest.mark.parametrize("points, cells, message", [
    (np.zeros((4, 2)), [[0, 1, 2, 3]], r"^points: expected shape \(n, 3\), got \(4, 2\)"),
    (np.zeros((4, 3), dtype=complex), [[0, 1, 2, 3]], r"^points: expected real numbers, got dtype complex128"),
    ("abc", [[0, 1, 2, 3]], r"^points: "),
    (np.eye(4, 3), np.array([[0, 1, 2, 3.0]]), r"^cells: expected integer indices, got dtype float64"),
    (np.eye(4, 3), [[0, 1, 2, 4]], r"^cells: index 4 at position 3 is out of range \(0 \.\. 4\)"),
    (np.eye(4, 3), [[0, 1, -1, 2]], r"^cells: index -1 at position 2 is out of range"),
    (np.eye(4, 3), [[0, 1, 2]], r"^cells: 3 vertices a cell is no cell type"),
    (np.eye(4, 3), {"tet": [[0, 1, 2]]}, r"^cells\['tet'\]: expected shape \(n, 4\), got \(1, 3\)"),
    (np.eye(4, 3), {"cube": [[0, 1, 2]]}, r"^cells: unknown cell type 'cube'"),
])
def test_wrong_arrays_raise_naming_the_argument(points, cells, message):
    with pytest.raises(polyvol.Error, match=message):
        polyvol.Grid.from_arrays(points, cells)


def test_wrong_fields_raise_naming_the_field():
    pts, tet = np.eye(4, 3), [[0, 1, 2, 3]]
    with pytest.raises(polyvol.Error, match=r"^fields\['t'\]: 3 values for 4 points and 1 cells"):
        polyvol.Grid.from_arrays(pts, tet, {"t": np.zeros(3)})
    with pytest.raises(polyvol.Error, match=r"^fields\['t'\]: expected real numbers"):
        polyvol.Grid.from_arrays(pts, tet, {"t": np.array(["a", "b", "c", "d"])})
    with pytest.raises(polyvol.Error, match=r"^fields\['v'\]: expected shape \(4,\) or \(4, 3\), got \(4, 2\)"):
        polyvol.Grid.from_arrays(pts, tet, {"v": np.zeros((4, 2))})
    with pytest.raises(polyvol.Error, match=r"^iblank: expected shape"):
        polyvol.Grid.curvilinear(np.zeros((2, 2, 2, 3)), iblank=np.ones((2, 2)))


def test_library_errors_carry_the_cli_message(tmp_path):
    bad = tmp_path / "short.xyz"
    bad.write_bytes(b"\x01\x00\x00\x00" * 3)
    with pytest.raises(polyvol.Error) as e:
        polyvol.load(str(bad))
    assert isinstance(e.value, ValueError)
    p = run_cli("info", bad, check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == "polyvol: " + str(e.value)
    with pytest.raises(polyvol.Error, match="^unknown option 'endianness'"):
        polyvol.load(FIN, endianness="big")
