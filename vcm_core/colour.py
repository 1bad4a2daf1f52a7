"""Colour spaces: materials and lights are linear RGB; images, ``#rrggbb`` strings and
pictures are sRGB (IEC 61966-2-1's transfer curve)."""

from __future__ import annotations

import numpy as np

_HEX_DIGITS = frozenset("0123456789abcdefABCDEF")


def is_hex(text: str) -> bool:
    """Whether ``text`` is a ``#rrggbb`` colour."""
    return len(text) == 7 and text[0] == "#" and all(c in _HEX_DIGITS for c in text[1:])


def to_linear(srgb: np.ndarray | tuple[float, ...]) -> np.ndarray:
    """sRGB values (0-1) as linear ones."""
    c = np.clip(np.asarray(srgb, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def to_srgb(linear: np.ndarray | tuple[float, ...]) -> np.ndarray:
    """Linear values as sRGB ones (0-1), clipped to the displayable range."""
    c = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def srgb_bytes(linear: np.ndarray) -> np.ndarray:
    """Linear values as 8-bit sRGB, as an image stores them."""
    return np.rint(to_srgb(linear) * 255.0).astype(np.uint8)


def hex_to_linear(hex_colour: str) -> tuple[float, float, float]:
    """``"#rrggbb"`` as linear RGB (the colour space of materials and lights)."""
    c = to_linear(np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)], dtype=np.float64) / 255.0)
    return (float(c[0]), float(c[1]), float(c[2]))
