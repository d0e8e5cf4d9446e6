"""The explicit inputs of perception's pair head: geometry of two rows, whether they share a category, and
which category factors (BabyAI: the colour) they share."""

from __future__ import annotations

import torch
from torch import Tensor

from ..features import CARRIED, CAT, HEIGHT, LEVEL, WIDTH, X, Y

PAIR_FEATURES = 10
"""Explicit geometry per (arg0, arg1) pair, see :func:`pair_features`."""


def pair_features(
    objects: Tensor, mask: Tensor, arg0: Tensor, arg1: Tensor, coord_scale: float = 8.0
) -> Tensor:
    """Geometry of row pairs: float (B, A, PAIR_FEATURES) for rows ``arg0``, ``arg1`` (A,) of ``objects``.

    Columns: dx, dy between top-left cells; x and y gaps between the footprints (<= 0 means they overlap on
    that axis, 1 means they touch); overlap (share a cell); edge-adjacent; level difference; both rows placed
    (neither carried nor unobservable); arg0 carried; arg1 carried. Geometry is zero unless both are placed.
    """
    a, b = objects[:, arg0], objects[:, arg1]  # (B, A, F)
    m_a, m_b = mask[:, arg0].bool(), mask[:, arg1].bool()

    def extent(o: Tensor) -> tuple[Tensor, Tensor, Tensor, Tensor]:
        return (
            o[..., X],
            o[..., Y],
            o[..., X] + o[..., WIDTH].clamp(min=1) - 1,
            o[..., Y] + o[..., HEIGHT].clamp(min=1) - 1,
        )

    ax0, ay0, ax1, ay1 = extent(a)
    bx0, by0, bx1, by1 = extent(b)
    gap_x = torch.maximum(bx0 - ax1, ax0 - bx1)
    gap_y = torch.maximum(by0 - ay1, ay0 - by1)
    overlap = (gap_x <= 0) & (gap_y <= 0)
    adjacent = ((gap_x == 1) & (gap_y <= 0)) | ((gap_y == 1) & (gap_x <= 0))
    placed = (a[..., CARRIED] == 0) & (b[..., CARRIED] == 0) & m_a & m_b
    geometry = torch.stack([bx0 - ax0, by0 - ay0, gap_x, gap_y], -1).float() / coord_scale
    flags = torch.stack([overlap, adjacent], -1).float()
    level = (a[..., LEVEL] - b[..., LEVEL]).float()[..., None] / 2.0
    geometry = torch.cat([geometry, flags, level], -1) * placed[..., None]
    carried = torch.stack([placed, a[..., CARRIED] > 0, b[..., CARRIED] > 0], -1).float()
    return torch.cat([geometry, carried], -1)


def same_category(objects: Tensor, mask: Tensor, arg0: Tensor, arg1: Tensor) -> Tensor:
    """float (B, A, 1): whether rows ``arg0`` and ``arg1`` (A,) have the same category (0 unless both are real).

    >>> objects = torch.tensor([[[3], [3], [5]]])
    >>> same_category(objects, torch.ones(1, 3), torch.tensor([0, 0]), torch.tensor([1, 2])).flatten().tolist()
    [1.0, 0.0]
    """
    real = mask[:, arg0].bool() & mask[:, arg1].bool()
    return ((objects[:, arg0, CAT] == objects[:, arg1, CAT]) & real).float()[..., None]


def shared_factors(objects: Tensor, mask: Tensor, arg0: Tensor, arg1: Tensor, table: Tensor) -> Tensor:
    """float (B, A, F): per category factor, whether rows ``arg0`` and ``arg1`` (A,) share a nonzero value.

    ``table`` (F, C) long gives each factor's value per category index (0: none; indices >= C have none), so
    two categories with no value never share it; 0 unless both rows are real.

    >>> colour = torch.tensor([[0, 1, 1, 2, 0]])  # categories 1 and 2 share colour 1, 3 has colour 2, 4 none
    >>> objects = torch.tensor([[[1], [2], [3], [4], [4]]])
    >>> shared_factors(objects, torch.ones(1, 5), torch.tensor([0, 0, 3]), torch.tensor([1, 2, 4]), colour)
    tensor([[[1.],
             [0.],
             [0.]]])
    """
    real = mask[:, arg0].bool() & mask[:, arg1].bool()
    size = table.shape[1]

    def values(rows: Tensor) -> Tensor:  # (B, A, F)
        category = objects[:, rows, CAT].long()
        inside = category < size
        return torch.where(inside[..., None], table.T[category.clamp(max=size - 1)], 0)

    v0, v1 = values(arg0), values(arg1)
    return ((v0 == v1) & (v0 > 0) & real[..., None]).float()
