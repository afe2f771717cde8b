#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Fields of known structure on a curvilinear block, for comparing decimation strategies
(issue 16): a shock (a steep tanh front over a gentle ramp), a thin layer (a Gaussian sheet
over a ramp), a smooth ramp (linear plus a gentle bend), and noise (2% of uniform random
values over a smooth wave). Writes one legacy VTK
structured grid per field into DIR:  bench/auto_fields.py DIR [N]
"""
import math
import os
import random
import sys


def main():
    out = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 40
    os.makedirs(out, exist_ok=True)
    rng = random.Random(16)
    pts = [(i / (n - 1), j / (n - 1), k / (n - 1)) for k in range(n) for j in range(n) for i in range(n)]
    fields = {
        "shock": lambda x, y, z: 1.0 + 0.5 * x + 2.0 * (1.0 + math.tanh((x + 0.3 * y - 0.6) / 0.02)),
        "layer": lambda x, y, z: 1.0 + y + 3.0 * math.exp(-(((z - 0.5 - 0.1 * math.sin(3 * x)) / 0.03) ** 2)),
        "ramp": lambda x, y, z: 2.0 * x + y + 0.3 * (z - 0.5) ** 2,
        "noise": lambda x, y, z: math.sin(3 * x) * math.cos(2 * y) + z + 0.02 * rng.random(),
    }
    for name, f in fields.items():
        path = os.path.join(out, name + ".vtk")
        with open(path, "w") as o:
            o.write("# vtk DataFile Version 3.0\n%s on a %d^3 block\nASCII\nDATASET STRUCTURED_GRID\n" % (name, n))
            o.write("DIMENSIONS %d %d %d\nPOINTS %d double\n" % (n, n, n, len(pts)))
            for p in pts:
                o.write("%.9g %.9g %.9g\n" % p)
            o.write("POINT_DATA %d\nSCALARS %s double 1\nLOOKUP_TABLE default\n" % (len(pts), name))
            for p in pts:
                o.write("%.12g\n" % f(*p))
        print(path)


if __name__ == "__main__":
    main()
