# SPDX-License-Identifier: MIT
"""Shared fixtures: the bundled blunt fin, the command line built beside the module."""
import json
import os
import subprocess

import numpy as np
import pytest

import polyvol  # at the top: a module that does not import fails every test, none is skipped

DATA = os.environ.get("POLYVOL_DATA", os.path.join(os.path.dirname(__file__), "..", "..", "examples", "data"))
CLI = os.environ.get("POLYVOL_CLI", "polyvol")
FIN = os.path.join(DATA, "bluntfinxyz.bin") + "+" + os.path.join(DATA, "bluntfinq.bin")
TF = os.path.join(DATA, "bluntfin_density_tf.json")


def run_cli(*args, check=True):
    """Runs the polyvol command; returns the completed process (text)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"polyvol {' '.join(map(str, args))} failed: {p.stderr}")
    return p


def cli_json(*args):
    """The command's --json without "notes": the CLI keeps its stderr notes there, the module
    leaves them on stderr, so the rest is what both report."""
    j = json.loads(run_cli(*args, "--json").stdout)
    assert isinstance(j.pop("notes"), list)
    return j


def without_timings(j):
    """A report without its timings (keys with "seconds" in them) and peak memory."""
    if isinstance(j, dict):
        return {k: without_timings(v) for k, v in j.items()
                if not ("seconds" in k or k == "peak_memory_bytes")}
    if isinstance(j, list):
        return [without_timings(v) for v in j]
    return j


def read_pfm(path):
    """A grey PFM as an (H, W) float32 array, row 0 at the top."""
    with open(path, "rb") as f:
        assert f.readline().strip() == b"Pf"
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    return data.reshape(h, w)[::-1]


@pytest.fixture(scope="module")
def fin():
    return polyvol.load(FIN)
