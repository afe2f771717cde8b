# SPDX-License-Identifier: MIT
"""Rendering: images equal to `polyvol render`'s files for the same arguments, stats equal to
its --json, and Ctrl-C."""
import os
import signal
import subprocess
import sys
import time

import matplotlib.image
import numpy as np
import pytest

import polyvol
from conftest import FIN, TF, read_pfm, run_cli, cli_json, without_timings


def test_xray_equals_the_cli_pfm(tmp_path, fin):
    out = tmp_path / "x.pfm"
    run_cli("render", FIN, "--xray", "0.5,3", "--view", "40,25", "--size", "160x120", "--out", out)
    img = fin.render(xray=(0.5, 3), view=(40, 25), size=(160, 120))
    assert isinstance(img, polyvol.Image) and isinstance(img, np.ndarray)
    assert img.shape == (120, 160) and img.dtype == np.float32
    assert img.normalisation == float(img.max())
    assert np.array_equal(img.normalised(), read_pfm(out))


def test_decimated_xray_equals_the_cli_pfm(tmp_path, fin):
    out = tmp_path / "x.pfm"
    run_cli("render", FIN, "--xray", "0.5,3", "--size", "128x128", "--decimate", "features", "--buckets", 4,
            "--out", out)
    lv = fin.decimate("features", buckets=4)
    img = fin.render(xray=(0.5, 3), size=(128, 128), level=lv)
    assert np.array_equal(img.normalised(), read_pfm(out))
    assert img.stats["decimation"]["grids"][0]["faces_kept"] == 43673


def test_colour_equals_the_cli_png_and_json(tmp_path, fin):
    out = tmp_path / "c.png"
    p = run_cli("render", FIN, "--tf", TF, "--size", "200x150", "--eye", "20,15,25", "--out", out, "--json")
    img = fin.render(tf=TF, size=(200, 150), eye=(20, 15, 25))
    assert img.shape == (150, 200, 4)
    png = np.round(matplotlib.image.imread(str(out))[..., :3] * 255).astype(np.uint8)
    assert np.array_equal(img.to_uint8(), png)
    import json
    j = json.loads(p.stdout)
    j.pop("out")
    assert j.pop("notes") == []  # the CLI's record of its stderr notes (none here)
    assert without_timings(img.stats) == without_timings(j)
    assert img.png()[:8] == b"\x89PNG\r\n\x1a\n" and img._repr_png_() == img.png()


def test_readme_figures_full_and_decimated(fin):
    full = fin.render(tf=TF, size=(500, 500))
    assert full.stats["faces_drawn"] == 79459 and full.stats["faces_culled"]["empty"] == 8698
    dec = fin.render(tf=TF, size=(500, 500), level=fin.decimate("features", buckets=4))
    assert dec.stats["faces_drawn"] == 26578


def test_frames_of_an_orbit(fin):
    imgs = fin.render(xray=(0.5, 3), size=(40, 30), frames=3, orbit=90)
    assert len(imgs) == 3
    one = fin.render(xray=(0.5, 3), size=(40, 30), view=(90, 20))
    # Frame 2 is 60 degrees further round than the first (azimuth 30); the three share one normalisation.
    assert np.array_equal(np.asarray(imgs[2]), np.asarray(one))
    assert imgs[0].normalisation == max(float(i.max()) for i in imgs)


def test_bad_render_arguments(fin):
    with pytest.raises(polyvol.Error, match="^render: give tf"):
        fin.render(size=(10, 10))
    with pytest.raises(polyvol.Error, match="^size:"):
        fin.render(xray=(0, 1), size=(0, 10))
    with pytest.raises(polyvol.Error, match="^overlap:"):
        fin.render(xray=(0, 1), size=(8, 8), overlap="max")
    with pytest.raises(polyvol.Error, match="^xray: needs lo < hi"):
        fin.render(xray=(1, 0))


def test_ctrl_c_interrupts_a_long_render():
    code = ("import polyvol, sys\n"
            f"s = polyvol.load({FIN!r})\n"
            "print('rendering', flush=True)\n"
            f"s.render(tf={TF!r}, size=(64, 64), frames=100000)\n"
            "print('finished', flush=True)\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=os.environ)
    assert p.stdout.readline() == "rendering\n"
    time.sleep(1.0)  # inside render(), with the GIL released
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    # An uncaught KeyboardInterrupt ends Python by SIGINT (so its parent sees the signal).
    assert p.returncode == -signal.SIGINT
    assert out == ""
    assert err.rstrip().endswith("KeyboardInterrupt")
    assert 'File "<string>", line 4' in err  # the render() call
    assert time.monotonic() - t0 < 5.0
