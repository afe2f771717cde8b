# SPDX-License-Identifier: MIT
"""The type stubs and docstrings cover the public API exactly."""
import ast
import os

import polyvol
from polyvol import _core

STUB = os.path.join(os.path.dirname(polyvol.__file__), "_core.pyi")


def stub_members():
    tree = ast.parse(open(STUB).read())
    classes = {}
    for n in tree.body:
        if isinstance(n, ast.ClassDef):  # methods, properties and annotated attributes
            classes[n.name] = {m.name if isinstance(m, ast.FunctionDef) else m.target.id
                               for m in n.body if isinstance(m, (ast.FunctionDef, ast.AnnAssign))}
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    return classes, functions


def public(cls):
    return {k for k in vars(cls) if not k.startswith("_") or k in ("_from_vtk_arrays",)}


def test_every_class_and_function_of_the_module_is_in_the_stub():
    classes, functions = stub_members()
    assert set(classes) == {"Error", "ImageBuffer", "TransferFunction", "Grid", "Level", "Scene"}
    assert functions == {"load", "info", "convert", "tetrahedralize"}
    for name in ("TransferFunction", "Grid", "Level", "Scene"):
        assert public(getattr(_core, name)) == classes[name] - {"__init__", "__len__", "__getitem__"}, name


def test_public_names_have_docstrings():
    for name in polyvol.__all__:
        assert getattr(polyvol, name).__doc__, name
    for cls in (polyvol.Scene, polyvol.Grid, polyvol.Level, polyvol.TransferFunction):
        for k in public(cls) - {"_from_vtk_arrays"}:
            assert getattr(cls, k).__doc__, f"{cls.__name__}.{k}"
