"""Drawing primitives for the renderer: shapes as minigrid point tests, cached masks and painting.

The categories' colours are catalog data (``colors:`` in ``tasks/_objects.yaml``); only the marks' fixed colours
are here.

A shape is a small tuple spec (``("circle", cx, cy, r)``, ``("rect", x0, x1, y0, y1)``, ...) in cell fractions;
its mask on a supersampled tile is computed once with minigrid's ``fill_coords`` and cached.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np
from minigrid.utils.rendering import (
    fill_coords,
    point_in_circle,
    point_in_line,
    point_in_rect,
    point_in_triangle,
    rotate_fn,
)

RGB = tuple[int, int, int]
Spec = tuple[Any, ...]

#: Glyphs of the categories (items draw them, furniture stamps them in a corner). No triangle: that is the agent.
SHAPES = ("circle", "square", "diamond", "ring", "plus", "bar")
OUTLINE, YELLOW, RED_DOT, DROP, ICE = (
    (20, 20, 20),
    (255, 230, 0),
    (230, 0, 0),
    (30, 110, 255),
    (190, 235, 255),
)


def _fn(spec: Spec) -> Callable[[float, float], bool]:
    kind, *p = spec
    if kind == "rect":
        return point_in_rect(*p)
    if kind == "circle":
        return point_in_circle(*p)
    if kind == "ring":
        outer, inner = point_in_circle(p[0], p[1], p[3]), point_in_circle(p[0], p[1], p[2])
        return lambda x, y: outer(x, y) and not inner(x, y)
    if kind == "tri":
        return point_in_triangle(p[0:2], p[2:4], p[4:6])
    if kind == "line":
        return point_in_line(*p)
    if kind == "rot":
        return rotate_fn(_fn(p[0]), p[1], p[2], p[3])
    if kind == "union":
        parts = [_fn(part) for part in p]
        return lambda x, y: any(part(x, y) for part in parts)
    raise ValueError(f"unknown shape {kind!r}")


@lru_cache(maxsize=4096)
def _mask(size: int, spec: Spec) -> np.ndarray:
    """Boolean mask of a primitive on a ``size`` x ``size`` supersampled tile (computed once with fill_coords)."""
    img = np.zeros((size, size), dtype=np.uint8)
    fill_coords(img, _fn(spec), 1)
    return img.astype(bool)


def paint(img: np.ndarray, color: RGB, *specs: Spec) -> None:
    """Paint the intersection of the primitives' masks."""
    mask = _mask(img.shape[0], specs[0])
    for spec in specs[1:]:
        mask = mask & _mask(img.shape[0], spec)
    img[mask] = color


def luma(c: RGB) -> float:
    """Perceived brightness (0..255)."""
    return 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]


def mix(c: RGB, other: RGB, t: float) -> RGB:
    """``c`` moved a fraction ``t`` towards ``other``."""
    return tuple(int(a + (b - a) * t) for a, b in zip(c, other, strict=True))  # type: ignore[return-value]


def speck_color(c: RGB) -> RGB:
    """Dust specks that show on ``c``."""
    return (90, 50, 15) if luma(c) > 110 else (225, 200, 150)


def dot(img: np.ndarray, x: float, y: float, r: float, color: RGB) -> None:
    """A state dot with a dark outline."""
    paint(img, OUTLINE, ("circle", x, y, r + 0.02))
    paint(img, color, ("circle", x, y, r))


def drop(img: np.ndarray, x: float, y: float, r: float) -> None:
    """The ``soaked`` water drop (with a light rim: drops often sit on blue sinks)."""
    for color, grow in ((ICE, 0.025), (DROP, 0.0)):
        paint(img, color, ("circle", x, y + 0.01, r + grow))
        paint(img, color, ("tri", x - r - grow, y, x, y - 2.2 * r - grow, x + r + grow, y))


def shape(name: str, cx: float, cy: float, r: float) -> Spec:
    """The spec of glyph ``name`` (one of :data:`SHAPES`) centred at ``(cx, cy)`` with radius ``r``."""
    if name == "circle":
        return ("circle", cx, cy, r)
    if name == "square":
        return ("rect", cx - 0.85 * r, cx + 0.85 * r, cy - 0.85 * r, cy + 0.85 * r)
    if name == "diamond":
        return ("rot", ("rect", cx - 0.8 * r, cx + 0.8 * r, cy - 0.8 * r, cy + 0.8 * r), cx, cy, math.pi / 4)
    if name == "ring":
        return ("ring", cx, cy, 0.5 * r, r)
    if name == "plus":
        arm = 0.38 * r
        return (
            "union",
            ("rect", cx - r, cx + r, cy - arm, cy + arm),
            ("rect", cx - arm, cx + arm, cy - r, cy + r),
        )
    if name == "bar":
        return ("rect", cx - 1.05 * r, cx + 1.05 * r, cy - 0.5 * r, cy + 0.5 * r)
    raise ValueError(f"unknown glyph {name!r} (valid choices: {', '.join(SHAPES)})")
