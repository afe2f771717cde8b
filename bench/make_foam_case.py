#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes an OpenFOAM case of a hexahedral block in OpenFOAM's own file syntax, independently
of polyvol (numpy only): constant/polyMesh (points, faces, owner, neighbour, boundary,
optionally cellZones), system/controlDict, and two time directories: 0 (uniform p and U)
and 0.5 (nonuniform p and U: smooth functions of the cell centre, plus a surfaceScalarField
phi that readers of volume fields skip).

Cell (i, j, k) is cell i + nx (j + ny k); point (i, j, k) is i + (nx+1) (j + (ny+1) k) at
(i, j, k) * h. Internal faces come first, ordered by owner then neighbour (OpenFOAM's
upper-triangular order), then the boundary patches. --split I cuts the internal x-faces at
x = I into two triangles each, so the cells on both sides become polyhedra (a hexahedron
with one face split in two).

  bench/make_foam_case.py OUT --n 100 100 100 [--binary] [--label-bits 32] [--scalar-bits 64]
"""
import argparse
import os

import numpy as np


def p_field(c):
    x, y, z = c[:, 0], c[:, 1], c[:, 2]
    return 1.0 + 0.5 * np.sin(2.0 * x) * np.cos(1.5 * y) + 0.25 * z


def u_field(c):
    return np.stack([c[:, 0] + 0.5 * c[:, 1], -c[:, 2], 0.125 * c[:, 0] * c[:, 1]], axis=1)


class Writer:
    def __init__(self, binary, label_bits, scalar_bits):
        self.binary = binary
        self.ltype = np.dtype("<i4" if label_bits == 32 else "<i8")
        self.stype = np.dtype("<f4" if scalar_bits == 32 else "<f8")
        self.arch = f"LSB;label={label_bits};scalar={scalar_bits}"

    def header(self, cls, location, obj, note=None, binary=None):
        fmt = "binary" if (self.binary if binary is None else binary) else "ascii"
        s = "/*--------------------------------*- C++ -*----------------------------------*\\\n"
        s += "  hand-made by polyvol's bench/make_foam_case.py (numpy), not by OpenFOAM\n"
        s += "\\*---------------------------------------------------------------------------*/\n"
        s += "FoamFile\n{\n    version     2.0;\n    format      %s;\n" % fmt
        s += '    arch        "%s";\n' % self.arch
        s += "    class       %s;\n" % cls
        if note:
            s += '    note        "%s";\n' % note
        s += '    location    "%s";\n    object      %s;\n}\n' % (location, obj)
        s += "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n"
        return s.encode()

    def labels(self, a):
        a = np.asarray(a)
        if self.binary:
            return b"%d(" % len(a) + a.astype(self.ltype).tobytes() + b")\n"
        return b"%d\n(\n" % len(a) + "\n".join(map(str, a.tolist())).encode() + b"\n)\n"

    def scalars(self, a):
        if self.binary:
            return b"%d(" % len(a) + np.asarray(a, dtype=self.stype).tobytes() + b")"
        return b"%d\n(\n" % len(a) + "\n".join(repr(float(v)) for v in a).encode() + b"\n)\n"

    def vectors(self, a):
        if self.binary:
            return b"%d(" % len(a) + np.asarray(a, dtype=self.stype).tobytes() + b")"
        rows = "\n".join("(%r %r %r)" % (float(x), float(y), float(z)) for x, y, z in a)
        return b"%d\n(\n" % len(a) + rows.encode() + b"\n)\n"


def block(nx, ny, nz, h, split):
    """points, faces (list of arrays), owner, neighbour, patches [(name, start, size)]."""
    pid = lambda i, j, k: i + (nx + 1) * (j + (ny + 1) * k)
    cid = lambda i, j, k: i + nx * (j + ny * k)
    I, J, K = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), np.arange(nz + 1), indexing="ij")
    pts = np.zeros(((nx + 1) * (ny + 1) * (nz + 1), 3))
    ids = pid(I, J, K).ravel()
    pts[ids, 0], pts[ids, 1], pts[ids, 2] = I.ravel() * h, J.ravel() * h, K.ravel() * h
    # Quads with normals +x, +y, +z at the low corner (i, j, k) of the face.
    fx = lambda i, j, k: np.stack([pid(i, j, k), pid(i, j + 1, k), pid(i, j + 1, k + 1), pid(i, j, k + 1)], axis=-1)
    fy = lambda i, j, k: np.stack([pid(i, j, k), pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j, k)], axis=-1)
    fz = lambda i, j, k: np.stack([pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k)], axis=-1)
    ci, cj, ck = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    ci, cj, ck = (a.transpose(2, 1, 0).ravel() for a in (ci, cj, ck))  # cell order: i fastest
    cells = cid(ci, cj, ck)
    # Internal faces per owner, neighbours ascending: +x (c+1), +y (c+nx), +z (c+nx*ny).
    quads, own, nei, tri = [], [], [], []
    for d, f, ok in ((0, fx, ci < nx - 1), (1, fy, cj < ny - 1), (2, fz, ck < nz - 1)):
        sel = ok
        i, j, k = ci[sel] + (d == 0), cj[sel] + (d == 1), ck[sel] + (d == 2)
        q = f(i, j, k)
        step = (1, nx, nx * ny)[d]
        o = cells[sel]
        quads.append(q)
        own.append(o)
        nei.append(o + step)
        tri.append(np.full(len(o), d == 0) & (np.isin(i, split) if d == 0 else False))
    q = np.concatenate(quads)
    o = np.concatenate(own)
    n = np.concatenate(nei)
    t = np.concatenate(tri)
    order = np.lexsort((n, o))
    q, o, n, t = q[order], o[order], n[order], t[order]
    faces = []
    owner, neighbour = [], []
    for face, a, b, s in zip(q, o, n, t):
        if s:
            faces += [face[[0, 1, 2]], face[[0, 2, 3]]]
            owner += [a, a]
            neighbour += [b, b]
        else:
            faces.append(face)
            owner.append(a)
            neighbour.append(b)
    patches = []
    # Boundary: six sides, outward.
    sides = [
        ("xmin", fx(0 * cj[ci == 0], cj[ci == 0], ck[ci == 0])[:, ::-1], cells[ci == 0]),
        ("xmax", fx(0 * cj[ci == nx - 1] + nx, cj[ci == nx - 1], ck[ci == nx - 1]), cells[ci == nx - 1]),
        ("ymin", fy(ci[cj == 0], 0 * ci[cj == 0], ck[cj == 0])[:, ::-1], cells[cj == 0]),
        ("ymax", fy(ci[cj == ny - 1], 0 * ci[cj == ny - 1] + ny, ck[cj == ny - 1]), cells[cj == ny - 1]),
        ("zmin", fz(ci[ck == 0], cj[ck == 0], 0 * ci[ck == 0])[:, ::-1], cells[ck == 0]),
        ("zmax", fz(ci[ck == nz - 1], cj[ck == nz - 1], 0 * ci[ck == nz - 1] + nz), cells[ck == nz - 1]),
    ]
    for name, fs, os_ in sides:
        patches.append((name, len(faces), len(fs)))
        faces += list(fs)
        owner += list(os_)
    return pts, faces, np.array(owner), np.array(neighbour), patches, nx * ny * nz


def cell_centres(nx, ny, nz, h):
    ci, cj, ck = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    return np.stack([(a.transpose(2, 1, 0).ravel() + 0.5) * h for a in (ci, cj, ck)], axis=1)


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--n", type=int, nargs=3, default=[2, 2, 2])
    ap.add_argument("--h", type=float, default=1.0, help="cell size")
    ap.add_argument("--binary", action="store_true")
    ap.add_argument("--label-bits", type=int, default=32, choices=[32, 64])
    ap.add_argument("--scalar-bits", type=int, default=64, choices=[32, 64])
    ap.add_argument("--split", type=int, nargs="*", default=[], help="x planes whose internal faces are cut in two")
    ap.add_argument("--zones", action="store_true", help="cellZones: 'left' (i = 0) and 'corner' (the last cell)")
    a = ap.parse_args()
    nx, ny, nz = a.n
    w = Writer(a.binary, a.label_bits, a.scalar_bits)
    pts, faces, owner, neighbour, patches, ncells = block(nx, ny, nz, a.h, a.split)
    poly = os.path.join(a.out, "constant", "polyMesh")
    note = "nPoints:%d  nCells:%d  nFaces:%d  nInternalFaces:%d" % (len(pts), ncells, len(faces), len(neighbour))
    write(os.path.join(poly, "points"), w.header("vectorField", "constant/polyMesh", "points") + w.vectors(pts) + b"\n")
    if a.binary:
        sizes = np.array([len(f) for f in faces])
        offsets = np.concatenate([[0], np.cumsum(sizes)])
        flat = np.concatenate(faces)
        body = w.labels(offsets) + w.labels(flat)
        write(os.path.join(poly, "faces"), w.header("faceCompactList", "constant/polyMesh", "faces") + body)
    else:
        rows = "\n".join("%d(%s)" % (len(f), " ".join(map(str, f.tolist()))) for f in faces)
        write(os.path.join(poly, "faces"),
              w.header("faceList", "constant/polyMesh", "faces") + b"%d\n(\n" % len(faces) + rows.encode() + b"\n)\n")
    write(os.path.join(poly, "owner"), w.header("labelList", "constant/polyMesh", "owner", note) + w.labels(owner))
    write(os.path.join(poly, "neighbour"),
          w.header("labelList", "constant/polyMesh", "neighbour", note) + w.labels(neighbour))
    b = w.header("polyBoundaryMesh", "constant/polyMesh", "boundary", binary=False) + b"%d\n(\n" % len(patches)
    for name, start, size in patches:
        b += b"    %s\n    {\n        type            wall;\n        nFaces          %d;\n        startFace       %d;\n    }\n" % (
            name.encode(), size, start)
    write(os.path.join(poly, "boundary"), b + b")\n")
    if a.zones:
        left = [c for c in range(ncells) if c % nx == 0]
        z = w.header("regIOobject", "constant/polyMesh", "cellZones") + b"2\n(\nleft\n{\n    type cellZone;\ncellLabels      List<label> "
        z += w.labels(left) + b";\n}\n\ncorner\n{\n    type cellZone;\ncellLabels      List<label> " + w.labels([ncells - 1])
        z += b";\n}\n)\n"
        write(os.path.join(poly, "cellZones"), z)
    ctl = w.header("dictionary", "system", "controlDict", binary=False)
    ctl += b"application icoFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\nendTime 0.5;\ndeltaT 0.5;\n"
    ctl += b"writeControl timeStep;\nwriteInterval 1;\nwriteFormat %s;\nwritePrecision 17;\n" % (b"binary" if a.binary else b"ascii")
    write(os.path.join(a.out, "system", "controlDict"), ctl)
    bnd = lambda uniform: b"boundaryField\n{\n" + b"".join(
        b"    %s\n    {\n        type fixedValue;\n        value uniform %s;\n    }\n" % (n.encode(), uniform) for n, _, _ in patches) + b"}\n"
    dims = {"p": b"[0 2 -2 0 0 0 0]", "U": b"[0 1 -1 0 0 0 0]"}
    write(os.path.join(a.out, "0", "p"), w.header("volScalarField", "0", "p") + b"dimensions %s;\n\ninternalField uniform 0;\n\n" % dims["p"] + bnd(b"0"))
    write(os.path.join(a.out, "0", "U"), w.header("volVectorField", "0", "U") + b"dimensions %s;\n\ninternalField uniform (1 0 0);\n\n" % dims["U"] + bnd(b"(0 0 0)"))
    c = cell_centres(nx, ny, nz, a.h)
    write(os.path.join(a.out, "0.5", "p"), w.header("volScalarField", "0.5", "p") + b"dimensions %s;\n\ninternalField nonuniform List<scalar> " % dims["p"]
          + w.scalars(p_field(c)) + b";\n\n" + bnd(b"0"))
    write(os.path.join(a.out, "0.5", "U"), w.header("volVectorField", "0.5", "U") + b"dimensions %s;\n\ninternalField nonuniform List<vector> " % dims["U"]
          + w.vectors(u_field(c)) + b";\n\n" + bnd(b"(0 0 0)"))
    write(os.path.join(a.out, "0.5", "phi"), w.header("surfaceScalarField", "0.5", "phi") + b"dimensions [0 3 -1 0 0 0 0];\n\ninternalField nonuniform List<scalar> "
          + w.scalars(np.zeros(len(neighbour))) + b";\n\nboundaryField\n{\n}\n")
    open(os.path.join(a.out, os.path.basename(os.path.normpath(a.out)) + ".foam"), "w").close()


if __name__ == "__main__":
    main()
