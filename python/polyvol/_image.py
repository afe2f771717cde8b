# SPDX-License-Identifier: MIT
"""polyvol.Image: a rendered image as a numpy array over the renderer's own pixels."""
from __future__ import annotations

import struct
import zlib

import numpy as np


class Image(np.ndarray):
    """A rendered image: an ``np.ndarray`` of float32, row 0 at the top.

    Colour: ``(H, W, 4)``, linear rgb composited over the background, and alpha = 1 -
    transmittance. X-ray: ``(H, W)``, the ramp's integral along each ray in grid units;
    ``normalisation`` is the largest value of the frames rendered together (what ``polyvol
    render --out x.pfm`` divides by). ``stats`` is what ``polyvol render --json`` prints.
    The pixels are not copied: the array's base is the ``polyvol._core.ImageBuffer`` that
    holds them. In Jupyter the image shows itself (``_repr_png_``).
    """

    stats: dict | None
    normalisation: float | None

    @classmethod
    def _from_buffer(cls, buffer, shape, stats, normalisation):
        img = np.ndarray.__new__(cls, shape, dtype=np.float32, buffer=buffer)
        img.stats = stats
        img.normalisation = normalisation
        return img

    def __array_finalize__(self, obj):
        if obj is None:
            return
        self.stats = getattr(obj, "stats", None)
        self.normalisation = getattr(obj, "normalisation", None)

    def normalised(self) -> np.ndarray:
        """An x-ray image as ``polyvol render --out x.pfm`` writes it: float32 value /
        normalisation (a plain array, a copy)."""
        if self.ndim != 2:
            raise ValueError("normalised: an x-ray image only")
        inv = 1.0 / self.normalisation if self.normalisation else 1.0
        return (np.asarray(self, dtype=np.float64) * inv).astype(np.float32)

    def to_uint8(self) -> np.ndarray:
        """8-bit pixels as ``polyvol render`` writes its PNG: rgb (colour) or value /
        normalisation (x-ray), clamped to [0, 1], times 255, rounded."""
        a = np.asarray(self)
        if a.ndim == 3:  # as write_png: in float32
            p = np.clip(a[..., :3], np.float32(0), np.float32(1)) * np.float32(255)
        else:  # as write_xray: in double, times 1 / normalisation
            inv = 1.0 / self.normalisation if self.normalisation else 1.0
            p = np.clip(a.astype(np.float64) * inv, 0.0, 1.0) * 255.0
        return np.floor(p.astype(np.float64) + 0.5).astype(np.uint8)

    def png(self) -> bytes:
        """The image as PNG bytes (8-bit RGB, or grey for x-ray)."""
        return _png_bytes(self.to_uint8())

    def save(self, path) -> None:
        """Writes the image as a PNG file."""
        with open(path, "wb") as f:
            f.write(self.png())

    def _repr_png_(self) -> bytes:
        return self.png()


def _png_bytes(pixels: np.ndarray) -> bytes:
    """A PNG of 8-bit grey (H, W) or RGB (H, W, 3) pixels, written with zlib alone."""
    h, w = pixels.shape[:2]
    colour_type = 2 if pixels.ndim == 3 else 0
    rows = np.ascontiguousarray(pixels).reshape(h, -1)
    raw = b"".join(b"\x00" + rows[y].tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, colour_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
