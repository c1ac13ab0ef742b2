"""Images as numpy arrays: PNG encoding and writing (the renderer's encoder)."""
from __future__ import annotations

import os

import numpy as np

from . import _carom


def encode_png(image: np.ndarray) -> bytes:
    """PNG bytes of an (H, W, 3) or (H, W, 4) uint8 array (an alpha channel is dropped)."""
    return _carom.encode_png(np.ascontiguousarray(image, dtype=np.uint8))


def write_png(path: str | os.PathLike, image: np.ndarray) -> None:
    """Writes an (H, W, 3) or (H, W, 4) uint8 array as PNG (under a temporary name, then renamed)."""
    _carom.write_png(os.fspath(path), np.ascontiguousarray(image, dtype=np.uint8))


__all__ = ["encode_png", "write_png"]
