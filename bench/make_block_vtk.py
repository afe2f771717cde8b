# SPDX-License-Identifier: MIT
"""Write a curvilinear block as a VTK legacy STRUCTURED_GRID file (binary, big-endian
float32) with one smooth point field "density", for bench/meshio_compare.sh.

    /usr/bin/python3 bench/make_block_vtk.py OUT.vtk [N]

N points along each axis (default 60): split 5 tetrahedra a hexahedron by
`polyvol tetrahedralize`, 60 gives 5 * 59^3 = 1,026,895 tetrahedra.
Needs numpy (python3-numpy, which python3-meshio depends on).
"""
import math
import sys

import numpy as np


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    out = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) == 3 else 60
    t = np.linspace(0.0, 1.0, n)
    # VTK order: x fastest, then y, then z.
    z, y, x = np.meshgrid(t, t, t, indexing="ij")
    # A gentle warp so the grid is curvilinear, not a box of equal cubes.
    px = x + 0.05 * np.sin(math.pi * y) * np.sin(math.pi * z)
    py = y + 0.05 * np.sin(math.pi * z) * np.sin(math.pi * x)
    pz = z + 0.05 * np.sin(math.pi * x) * np.sin(math.pi * y)
    points = np.stack([px, py, pz], axis=-1).reshape(-1, 3)
    density = 1.0 + 0.5 * np.sin(2 * math.pi * px) * np.cos(2 * math.pi * py) * np.exp(-pz)
    density = density.reshape(-1)
    with open(out, "wb") as f:
        f.write(b"# vtk DataFile Version 3.0\n")
        f.write(b"polyvol benchmark block\n")
        f.write(b"BINARY\n")
        f.write(b"DATASET STRUCTURED_GRID\n")
        f.write(f"DIMENSIONS {n} {n} {n}\n".encode())
        f.write(f"POINTS {n ** 3} float\n".encode())
        f.write(points.astype(">f4").tobytes())
        f.write(b"\n")
        f.write(f"POINT_DATA {n ** 3}\n".encode())
        f.write(b"SCALARS density float 1\n")
        f.write(b"LOOKUP_TABLE default\n")
        f.write(density.astype(">f4").tobytes())
        f.write(b"\n")


if __name__ == "__main__":
    main()
