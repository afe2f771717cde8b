# SPDX-License-Identifier: MIT
"""Type stubs of the polyvol package."""
from typing import Any

from ._core import Error as Error
from ._core import Grid as Grid
from ._core import ImageBuffer as ImageBuffer
from ._core import Level as Level
from ._core import Scene as Scene
from ._core import TransferFunction as TransferFunction
from ._core import convert as convert
from ._core import info as info
from ._core import load as load
from ._core import tetrahedralize as tetrahedralize
from ._image import Image as Image

__version__: str

def from_vtk(obj: Any, name: str = "grid") -> Grid | Scene: ...
def to_vtk(obj: Grid | Scene) -> Any: ...
