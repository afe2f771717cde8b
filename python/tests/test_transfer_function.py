# SPDX-License-Identifier: MIT
"""Transfer functions from points and JSON, to JSON."""
import json
import math

import pytest

import polyvol
from conftest import TF


def test_points_give_extinction_per_unit_length():
    tf = polyvol.TransferFunction([(0.0, (0, 0, 1)), (1.0, (1, 0, 0))], [(0.0, 0.0), (1.0, 0.5)],
                                  field="density", opacity_unit_length=2.0)
    assert tf.field == "density"
    assert tf.color_points == [(0.0, (0.0, 0.0, 1.0)), (1.0, (1.0, 0.0, 0.0))]
    assert tf.opacity_points[1][1] == pytest.approx(-math.log(0.5) / 2.0, rel=1e-15)
    assert tf.rgb(0.25) == pytest.approx((0.25, 0.0, 0.75))
    back = polyvol.TransferFunction.from_json(tf.to_json())
    assert back.color_points == tf.color_points and back.field == "density"
    assert back.opacity_points == pytest.approx(tf.opacity_points, rel=1e-15)


def test_file_dict_and_paraview_json():
    tf = polyvol.TransferFunction.read(TF)
    with open(TF) as f:
        d = json.load(f)
    assert polyvol.TransferFunction.from_json(d).color_points == tf.color_points
    pv = [{"RGBPoints": [0, 0, 0, 1, 2, 1, 1, 0], "Points": [0, 0, 0.5, 0, 2, 1, 0.5, 0]}]
    p = polyvol.TransferFunction.from_json(pv, field="mach", opacity_unit_length=0.5)
    assert p.field == "mach" and p.color_points[1] == (2.0, (1.0, 1.0, 0.0))


def test_bad_points_raise():
    with pytest.raises(polyvol.Error, match="^TransferFunction: colour point 1: values must increase"):
        polyvol.TransferFunction([(1.0, (0, 0, 1)), (0.0, (1, 0, 0))], [(0.0, 0.1)])
    with pytest.raises(polyvol.Error, match=r"^color: each point is \(value, \(r, g, b\)\)"):
        polyvol.TransferFunction([(1.0, (0, 0))], [(0.0, 0.1)])
