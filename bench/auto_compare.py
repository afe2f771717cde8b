#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The automatic strategy against every paper strategy (plain and with the linear relaxation)
at one target decimation, on the bundled data and on fields of known structure (issue 16).
Each level's error is the paper's metric (16 views, two ramps for CFD data, 500 x 500):

  /usr/bin/python3 bench/auto_compare.py BUILD_DIR [TARGET] [--markdown FILE]

Prints one row per data set: each strategy's decimation and error, the best of the others,
auto's choice and its ratio to that best. Makes the constructed fields with auto_fields.py.
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "examples", "data")
STRATEGIES = [(s, lin) for s in ("uniform-range", "uniform-histogram", "curvature", "features") for lin in (None, 0.005)]


def error_of(polyvol, spec, extra, strategy, target, linear=None):
    cmd = [polyvol, "error", *spec.split(), *extra, "--strategy", strategy, "--target", str(target), "--json"]
    if linear is not None:
        cmd += ["--linear", str(linear)]
    j = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return j


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    build = args[0]
    target = float(args[1]) if len(args) > 1 else 0.6
    markdown = sys.argv[sys.argv.index("--markdown") + 1] if "--markdown" in sys.argv else None
    polyvol = os.path.join(build, "cli", "polyvol")
    fields_dir = tempfile.mkdtemp(prefix="polyvol-auto-")
    subprocess.run([sys.executable, os.path.join(HERE, "auto_fields.py"), fields_dir, "40"], check=True,
                   capture_output=True)
    fin = os.path.join(DATA, "bluntfinxyz.bin") + "+" + os.path.join(DATA, "bluntfinq.bin")
    multi = os.path.join(DATA, "multi-bin.xyz") + "+" + os.path.join(DATA, "multi-bin.q")
    sets = [("blunt fin, density", fin, []), ("blunt fin as tetrahedra", fin, ["--tetrahedra"]),
            ("two-block scene, density", multi, [])]
    for name in ("shock", "layer", "ramp", "noise"):
        sets.append((name + " (40^3 block)", os.path.join(fields_dir, name + ".vtk"), ["--field", name]))
    lines = ["| data | " + " | ".join(s + ("+linear" if l else "") for s, l in STRATEGIES) +
             " | best other | auto (its choice) | auto / best |",
             "| --- |" + " ---: |" * (len(STRATEGIES) + 3)]
    for title, spec, extra in sets:
        cells, best = [], None
        for s, lin in STRATEGIES:
            j = error_of(polyvol, spec, extra, s, target, lin)
            cells.append("%.4f (%.1f%%)" % (j["error"], 100 * j["decimation"]))
            if abs(j["decimation"] - target) <= 0.02 and (best is None or j["error"] < best):
                best = j["error"]
        j = error_of(polyvol, spec, extra, "auto", target)
        chosen = j["auto"]["chosen"] + (" %g" % j["auto"]["linear"] if j["auto"]["linear"] else "")
        ratio = "%.2f" % (j["error"] / best) if best else "-"
        lines.append("| %s | %s | %s | %.4f (%.1f%%, %s, %.1f s) | %s |" %
                     (title, " | ".join(cells), "%.4f" % best if best else "-", j["error"], 100 * j["decimation"],
                      chosen, j["auto"]["seconds"], ratio))
        print(lines[-1], flush=True)
    if markdown:
        with open(markdown, "w") as o:
            o.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
