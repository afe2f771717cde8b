#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The blunt fin from Python: load it, decimate 60% of its faces, render it full and decimated
side by side with matplotlib, print the paper's x-ray error.

    PYTHONPATH=build/python python3 examples/python/bluntfin.py [OUT_DIR]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import polyvol  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
data = os.environ.get("POLYVOL_DATA", os.path.join(here, "..", "data"))
out_dir = sys.argv[1] if len(sys.argv) > 1 else "out"
os.makedirs(out_dir, exist_ok=True)

scene = polyvol.load(os.path.join(data, "bluntfinxyz.bin") + "+" + os.path.join(data, "bluntfinq.bin"))
grid = scene.grids[0]
print(f"{grid.name}: {grid.kind} {grid.dims}, {grid.n_faces} faces, "
      f"density {grid.fields['density'].min():.4f} .. {grid.fields['density'].max():.4f}")

tf = polyvol.TransferFunction.read(os.path.join(data, "bluntfin_density_tf.json"))
level = scene.decimate("features", target=0.6)
print(f"features, N = {level.n}: {100 * level.decimation:.1f}% of {level.faces} faces removed")

full = scene.render(tf=tf, size=(500, 500))
decimated = scene.render(tf=tf, size=(500, 500), level=level)
fig, axes = plt.subplots(1, 2, figsize=(10, 5.3))
for ax, img, title in ((axes[0], full, "full"), (axes[1], decimated, f"decimated {100 * level.decimation:.0f}%")):
    ax.imshow(img[..., :3].clip(0, 1))
    ax.set_title(f"{title}: {img.stats['faces_drawn']} faces, {1e3 * img.stats['frame_seconds']:.0f} ms")
    ax.axis("off")
fig.tight_layout()
path = os.path.join(out_dir, "bluntfin_side_by_side.png")
fig.savefig(path, dpi=100)
print(f"wrote {path}")

err = scene.error(level)
print(f"x-ray error {err['error']:.4f} over {len(err['views'])} image pairs "
      f"(max view error {err['max_view_error']:.4f})")
