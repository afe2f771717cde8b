# SPDX-License-Identifier: MIT
"""Decimation levels: the CLI's figures, masks equal to `decimate --out`'s kept faces."""
import numpy as np
import pytest

import polyvol
from conftest import FIN, TF, cli_json, run_cli, without_timings


def test_features_4_is_the_readme_figure(fin):
    lv = fin.decimate("features", buckets=4)
    assert lv.faces == 115816
    assert lv.faces_kept == 43673
    assert round(100 * lv.decimation, 1) == 62.3
    assert lv.n == 4 and len(lv.boundaries) == 4
    j = cli_json("decimate", FIN, "--strategy", "features", "--buckets", 4)
    assert without_timings(lv.report()) == without_timings(j)


def test_masks_equal_the_cli_kept_faces(tmp_path, fin):
    import vtkmodules.all as vtk
    from vtkmodules.util.numpy_support import vtk_to_numpy
    out = tmp_path / "kept.vtk"
    run_cli("decimate", FIN, "--strategy", "uniform-histogram", "--buckets", 6, "--out", out)
    lv = fin.decimate("uniform-histogram", buckets=6)
    mask = lv.masks[0]
    assert mask.dtype == np.bool_ and mask.shape == (115816,)
    assert int(mask.sum()) == lv.faces_kept
    r = vtk.vtkPolyDataReader()
    r.SetFileName(str(out))
    r.Update()
    polys = r.GetOutput().GetPolys()
    conn = vtk_to_numpy(polys.GetConnectivityArray()).reshape(-1, 4)
    kept = fin.grids[0].faces[mask]
    assert np.array_equal(conn, kept.astype(conn.dtype))
    # Vertex masks: a face is kept exactly when its four vertices are.
    vm = lv.vertex_masks[0]
    assert np.array_equal(vm[fin.grids[0].faces].all(axis=1), mask)


def test_target_and_linear_and_keep(fin):
    lv = fin.decimate("features", target=0.6)
    j = cli_json("decimate", FIN, "--strategy", "features", "--target", 0.6)
    assert without_timings(lv.report()) == without_timings(j)
    lin = fin.decimate("features", buckets=4, linear=0.005)
    assert lin.strategy == "features+linear" and lin.decimation > fin.decimate("features", buckets=4).decimation
    kept = fin.decimate("features", buckets=4, keep=["box:-8,0,0,15,9,6"])
    assert kept.faces_kept == kept.faces  # the box holds every vertex


def test_isolated_removals_are_the_clis(fin):
    iso = fin.decimate("features", buckets=4, linear=0.05, isolated=True)
    j = cli_json("decimate", FIN, "--strategy", "features", "--buckets", 4, "--linear", 0.05, "--isolated")
    assert without_timings(iso.report()) == without_timings(j)
    assert j["isolated"] is True and iso.strategy == "features+linear+isolated"
    # No two vertices the plane fits removed are neighbours: fewer go than without isolation.
    assert iso.faces_kept > fin.decimate("features", buckets=4, linear=0.05).faces_kept
    with pytest.raises(polyvol.Error, match="--isolated goes with --linear TOL"):
        fin.decimate("features", buckets=4, isolated=True)


def test_tf_strategy_takes_the_transfer_function(fin):
    lv = fin.decimate("tf", tf=TF)
    j = cli_json("decimate", FIN, "--strategy", "tf", "--tf", TF)
    assert lv.boundaries == j["boundaries"]
    assert lv.faces_kept == j["grids"][0]["faces_kept"] == 69088


def test_levels_switch_without_recomputing(fin):
    a = fin.decimate("features", buckets=4)
    b = fin.decimate("uniform-range", buckets=8)
    built = fin.sessions_built
    ia = fin.render(tf=TF, size=(96, 80), level=a)
    fin.render(tf=TF, size=(96, 80), level=b)
    ia2 = fin.render(tf=TF, size=(96, 80), level=a)
    assert np.array_equal(ia, ia2)
    assert ia.stats["faces_drawn"] == ia2.stats["faces_drawn"]
    assert fin.sessions_built == built


@pytest.mark.parametrize("kwargs, options", [
    (dict(strategy="user"), ["--strategy", "user"]),
    (dict(strategy="features"), ["--strategy", "features"]),
    (dict(strategy="features", buckets=3, target=0.5), ["--strategy", "features", "--buckets", 3, "--target", 0.5]),
    (dict(strategy="local", linear=0.1), ["--strategy", "local", "--linear", 0.1]),
])
def test_bad_level_requests_raise_the_cli_message(fin, kwargs, options):
    with pytest.raises(polyvol.Error) as e:
        fin.decimate(**kwargs)
    p = run_cli("decimate", FIN, *options, check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == "polyvol: " + str(e.value)


def test_bad_region_names_keep(fin):
    with pytest.raises(polyvol.Error, match="^keep: "):
        fin.decimate("features", buckets=4, keep=["cube:1,2,3"])


def test_auto_chooses_as_the_cli_does(fin):
    lv = fin.decimate("auto", target=0.6)
    j = cli_json("decimate", FIN, "--strategy", "auto", "--target", 0.6)
    assert lv.faces_kept == sum(g["faces_kept"] for g in j["grids"]) == 47123
    rep = lv.report()
    assert rep["auto"]["chosen"] == j["auto"]["chosen"] == "uniform-histogram+linear"
    assert len(rep["auto"]["candidates"]) == 20
    with pytest.raises(polyvol.Error, match="auto needs --target"):
        fin.decimate("auto")


def test_auto_with_a_maximum_error_chooses_as_the_cli_does(fin):
    lv = fin.decimate("auto", max_error=0.05)
    j = cli_json("decimate", FIN, "--strategy", "auto", "--max-error", 0.05)
    assert lv.faces_kept == sum(g["faces_kept"] for g in j["grids"]) == 45648
    rep = lv.report()
    assert rep["auto"]["mode"] == j["auto"]["mode"] == "max-error"
    assert rep["auto"]["chosen"] == j["auto"]["chosen"] == "features+linear"
    assert rep["auto"]["chosen_judged_error"] <= 0.05
    with pytest.raises(polyvol.Error, match="give --target or --max-error, not both"):
        fin.decimate("auto", target=0.6, max_error=0.05)
