# SPDX-License-Identifier: MIT
"""polyvol: decimate and volume-render irregular CFD grids (Gibbs et al. 1997, and beyond).

    import polyvol
    scene = polyvol.load("bluntfinxyz.bin+bluntfinq.bin")
    level = scene.decimate("features", target=0.6)
    image = scene.render(tf="bluntfin_density_tf.json", level=level, size=(500, 500))
    print(scene.error(level)["error"])

Arrays come as numpy views of the library's memory where the layout allows (points, cells,
faces, fields, masks, images); errors raise polyvol.Error (a ValueError) with the message the
``polyvol`` command prints; long calls release the GIL, and Ctrl-C interrupts them.
"""
from __future__ import annotations

from ._core import (Error, Grid, ImageBuffer, Level, Scene, TransferFunction, convert, info, load,
                    tetrahedralize)
from ._image import Image
from ._vtk import from_vtk, to_vtk

__all__ = ["Error", "Grid", "Image", "ImageBuffer", "Level", "Scene", "TransferFunction", "convert",
           "from_vtk", "info", "load", "tetrahedralize", "to_vtk"]
__version__ = "0.1.0"
