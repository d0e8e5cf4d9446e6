"""Observation batches as tensors, and the per-row and agent features the encoders read.

:func:`obs_to_tensors` batches observation dicts (architecture.md section 3.2) into padded tensors;
:func:`featurize` turns such a batch into the encoder's inputs (category, :func:`row_features`,
:func:`agent_features`, direction, mask, roles). Training computes the features of a whole dataset once
(:func:`featurize`), so a minibatch is only an index into precomputed tensors; acting featurizes on the fly.
Rows are described by their category and by geometry relative to the agent, never by object names or row ids,
so a model trained with one package can be run with three. With ``inputs="raw"`` (the paper's inputs, a switch
of :mod:`.switches`) :func:`raw_row_features` and :func:`raw_agent_features` take their place, with the same
widths (so the networks are the same): absolute positions, nothing derived from where the agent is.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import torch
import torch.nn.functional as F
from torch import Tensor

from minibehavior_abil.env.world import DIR_TO_VEC

NUM_OBJECT_FEATURES = 15
"""Columns of ``objects``: category, x, y, level, width, height, carried, then 8 state bits."""
CAT, X, Y, LEVEL, WIDTH, HEIGHT, CARRIED = range(7)
STATES = slice(7, 15)
ROW_GEOMETRY_FEATURES = 24
"""Numeric features per row before roles (see :func:`row_features`)."""
AGENT_FEATURES = 10
"""Agent token inputs: hands-free, 4 walkable flags, nearest doorway (dx, dy, forward, right), has a doorway."""


def _as_batched(obs: Mapping[str, object]) -> dict[str, np.ndarray]:
    """One observation dict (unbatched or batched) as numpy arrays with a leading batch axis."""
    out = {k: np.asarray(v.detach().cpu() if torch.is_tensor(v) else v) for k, v in obs.items()}
    if "objects" not in out:
        raise KeyError(f"observation dict has no 'objects' key (keys: {sorted(out)})")
    if out["objects"].ndim == 2:
        out = {k: v[None] for k, v in out.items()}
    return out


def obs_to_tensors(
    obs: Mapping[str, object] | Sequence[Mapping[str, object]], device: torch.device | str | None = None
) -> dict[str, Tensor]:
    """Batch observations into tensors, padding object rows to the largest N in the batch.

    Args:
        obs: one observation dict (unbatched ``objects`` (N, F), or batched (B, N, F)) or a sequence of them;
            N may differ between the items (e.g. 1 package in training, 3 in evaluation).
        device: where to put the tensors.

    Returns:
        ``objects`` long (B, N, F), ``mask`` bool (B, N) (False on padding and unobservable rows), ``valid``
        bool (B, N) (True on real rows, observable or not), ``agent`` long (B, 3), ``carrying`` long (B, 1),
        ``surroundings`` long (B, 4) (walkable front, right, back, left; zeros when absent), ``doors`` long
        (B, D, 2) (doorway cells, -1 padding), and ``roles`` float (B, N, R) when any input has roles.

    >>> t = obs_to_tensors([{"objects": np.zeros((2, 15)), "mask": np.ones(2), "agent": np.zeros(3),
    ...                      "carrying": np.array([-1])},
    ...                     {"objects": np.zeros((3, 15)), "mask": np.ones(3), "agent": np.zeros(3),
    ...                      "carrying": np.array([-1])}])
    >>> tuple(t["objects"].shape), t["mask"].sum().item(), t["valid"].sum().item()
    ((2, 3, 15), 5, 5)
    """
    items = [_as_batched(obs)] if isinstance(obs, Mapping) else [_as_batched(o) for o in obs]
    if not items:
        raise ValueError("obs_to_tensors needs at least one observation")
    n_max = max(it["objects"].shape[1] for it in items)
    n_roles = max((it["roles"].shape[2] for it in items if "roles" in it), default=0)
    d_max = max((it["doors"].shape[1] for it in items if "doors" in it), default=1)
    padded = [_padded(it, n_max, n_roles, d_max) for it in items]
    keys = [k for k in padded[0] if k != "roles" or n_roles]
    out = {k: padded[0][k] if len(padded) == 1 else np.concatenate([p[k] for p in padded]) for k in keys}
    return {k: torch.from_numpy(v).to(device) for k, v in out.items()}


def _padded(item: dict[str, np.ndarray], n_max: int, n_roles: int, d_max: int) -> dict[str, np.ndarray]:
    """One batched item with its rows padded to ``n_max``, roles to ``n_roles`` and doorways to ``d_max``."""
    b, n = item["objects"].shape[:2]
    if item["objects"].shape[2] != NUM_OBJECT_FEATURES:
        raise ValueError(f"objects must have {NUM_OBJECT_FEATURES} columns, got {item['objects'].shape}")
    pad = n_max - n
    roles = item.get("roles", np.zeros((b, n, 0), dtype=np.float32)).astype(np.float32)
    if pad or roles.shape[2] != n_roles:
        roles = np.pad(roles, ((0, 0), (0, pad), (0, n_roles - roles.shape[2])))
    doors = item.get("doors", np.full((b, 1, 2), -1)).astype(np.int64).reshape(b, -1, 2)
    if doors.shape[1] != d_max:
        doors = np.pad(doors, ((0, 0), (0, d_max - doors.shape[1]), (0, 0)), constant_values=-1)
    return {
        "objects": _pad_rows(item["objects"].astype(np.int64), pad),
        "mask": _pad_rows(item["mask"].astype(bool), pad),
        "valid": _pad_rows(np.ones((b, n), dtype=bool), pad),
        "agent": item["agent"].astype(np.int64).reshape(b, 3),
        "carrying": item["carrying"].astype(np.int64).reshape(b, 1),
        "surroundings": item.get("surroundings", np.zeros((b, 4))).astype(np.int64).reshape(b, 4),
        "doors": doors,
        "roles": roles,
    }


def _pad_rows(array: np.ndarray, pad: int) -> np.ndarray:
    """Pad axis 1 (object rows) with zeros; a no-op (no copy) when ``pad`` is 0."""
    if not pad:
        return array
    widths = [(0, 0)] * array.ndim
    widths[1] = (0, pad)
    return np.pad(array, widths)


def index_obs(obs: Mapping[str, Tensor], index: Tensor) -> dict[str, Tensor]:
    """Select batch rows ``index`` (any shape) of every tensor; the index shape replaces the batch axis."""
    return {k: v[index] for k, v in obs.items()}


def agent_features(obs: Mapping[str, Tensor], coord_scale: float = 8.0) -> Tensor:
    """Agent token inputs, float (B, AGENT_FEATURES): hands free, walkable cells around, nearest doorway."""
    b = obs["agent"].shape[0]
    ax, ay, adir = (obs["agent"][:, i, None] for i in range(3))  # (B, 1) each
    handsfree = (obs["carrying"][:, :1] < 0).float()
    around = obs.get("surroundings", obs["agent"].new_zeros(b, 4)).float()
    doors = obs.get("doors", obs["agent"].new_full((b, 1, 2), -1))
    present = doors[..., 0] >= 0  # (B, D)
    dx, dy = doors[..., 0] - ax, doors[..., 1] - ay
    dist = (dx.abs() + dy.abs()).masked_fill(~present, 10**6)
    nearest = dist.argmin(1, keepdim=True)  # (B, 1)
    dx, dy = dx.gather(1, nearest), dy.gather(1, nearest)
    dirs = torch.tensor(DIR_TO_VEC, device=dx.device)
    fwd, right = dirs[adir.squeeze(1) % 4], dirs[(adir.squeeze(1) + 1) % 4]
    ego = torch.cat([dx * fwd[:, :1] + dy * fwd[:, 1:], dx * right[:, :1] + dy * right[:, 1:]], -1)
    has = present.any(1, keepdim=True)
    door = torch.cat([dx, dy, ego], -1).float() / coord_scale * has
    return torch.cat([handsfree, around, door, has.float()], -1)


def row_features(obs: Mapping[str, Tensor], coord_scale: float = 8.0) -> Tensor:
    """Numeric per-row features relative to the agent, float (B, N, ROW_GEOMETRY_FEATURES).

    Columns: dx, dy to the top-left cell; dx, dy to the nearest covered cell; that offset in the agent's frame
    (forward, right); faces-it and stands-on-it flags; level one-hot over -1 (furniture), 0, 1, 2; width,
    height; carried; 8 state bits; observed (the ``mask``). Carried and unobservable rows have zero geometry
    and level. Distances are divided by ``coord_scale``.
    """
    o = obs["objects"]
    ax, ay, adir = (obs["agent"][:, i, None] for i in range(3))  # (B, 1) each
    x, y, w, h = o[..., X], o[..., Y], o[..., WIDTH].clamp(min=1), o[..., HEIGHT].clamp(min=1)
    placed = (o[..., CARRIED] == 0) & (x >= 0) & obs["mask"].bool()
    dirs = torch.tensor(DIR_TO_VEC, device=o.device)
    fwd, right = dirs[adir.squeeze(1) % 4], dirs[(adir.squeeze(1) + 1) % 4]  # (B, 2) each
    nx = torch.maximum(torch.minimum(ax, x + w - 1), x) - ax  # (B, N)
    ny = torch.maximum(torch.minimum(ay, y + h - 1), y) - ay
    ego_f = nx * fwd[:, :1] + ny * fwd[:, 1:]
    ego_r = nx * right[:, :1] + ny * right[:, 1:]
    fx, fy = ax + fwd[:, :1], ay + fwd[:, 1:]

    def covers(cx: Tensor, cy: Tensor) -> Tensor:
        return (cx >= x) & (cx < x + w) & (cy >= y) & (cy < y + h)

    geometry = torch.stack([x - ax, y - ay, nx, ny, ego_f, ego_r], -1).float() / coord_scale
    flags = torch.stack([covers(fx, fy), covers(ax, ay)], -1).float()
    geometry = torch.cat([geometry, flags], -1) * placed[..., None]
    level = F.one_hot((o[..., LEVEL] + 1).clamp(0, 3), 4).float() * placed[..., None]
    size = torch.stack([w, h], -1).float() / 4.0
    bits = torch.cat([o[..., CARRIED : CARRIED + 1], o[..., STATES]], -1).float()
    return torch.cat([geometry, level, size, bits, obs["mask"][..., None].float()], -1)


def raw_row_features(obs: Mapping[str, Tensor], coord_scale: float = 8.0) -> Tensor:
    """The paper's per-item inputs, float (B, N, ROW_GEOMETRY_FEATURES): nothing relative to the agent.

    Columns: absolute x, y (divided by ``coord_scale``); level one-hot over -1 (furniture), 0, 1, 2; width,
    height; carried; 8 state bits; observed (the ``mask``); zeros up to the width of :func:`row_features`.
    Carried and unobservable rows have zero position and level (the paper lists a carried item at (-1, -1)).
    """
    o = obs["objects"]
    placed = (o[..., CARRIED] == 0) & (o[..., X] >= 0) & obs["mask"].bool()
    position = torch.stack([o[..., X], o[..., Y]], -1).float() / coord_scale * placed[..., None]
    level = F.one_hot((o[..., LEVEL] + 1).clamp(0, 3), 4).float() * placed[..., None]
    size = torch.stack([o[..., WIDTH].clamp(min=1), o[..., HEIGHT].clamp(min=1)], -1).float() / 4.0
    bits = torch.cat([o[..., CARRIED : CARRIED + 1], o[..., STATES]], -1).float()
    parts = [position, level, size, bits, obs["mask"][..., None].float()]
    used = sum(p.shape[-1] for p in parts)
    return torch.cat([*parts, position.new_zeros(*position.shape[:-1], ROW_GEOMETRY_FEATURES - used)], -1)


def raw_agent_features(obs: Mapping[str, Tensor], coord_scale: float = 8.0) -> Tensor:
    """The paper's robot inputs besides its direction, float (B, AGENT_FEATURES): hands free, absolute x, y,
    zeros up to the width of :func:`agent_features` (no walkable neighbours, no doorway)."""
    handsfree = (obs["carrying"][:, :1] < 0).float()
    position = obs["agent"][:, :2].float() / coord_scale
    return torch.cat([handsfree, position, position.new_zeros(len(position), AGENT_FEATURES - 3)], -1)


FEATURE_KEYS = ("category", "row_features", "agent_features", "direction", "mask", "roles")
"""What :func:`featurize` returns (``roles`` only when the batch has roles): all an encoder reads."""


def featurize(
    obs: Mapping[str, Tensor], coord_scale: float = 8.0, keep_raw: bool = False, inputs: str = "engineered"
) -> dict[str, Tensor]:
    """The encoder's inputs for a batch from :func:`obs_to_tensors`, computed once.

    Returns ``category`` long (B, N), ``row_features`` float (B, N, ROW_GEOMETRY_FEATURES), ``agent_features``
    float (B, AGENT_FEATURES), ``direction`` long (B,), ``mask`` bool (B, N) and, when present, ``roles`` float
    (B, N, R). With ``keep_raw`` the raw observation tensors are kept beside them (perception reads ``objects``
    for its pair geometry). ``inputs`` ``raw`` gives the paper's inputs (:func:`raw_row_features`,
    :func:`raw_agent_features`) instead of the engineered ones.
    """
    if inputs not in INPUTS:
        raise ValueError(f"inputs={inputs!r}: expected one of {', '.join(INPUTS)}")
    rows, agent = INPUTS[inputs]
    features = {
        "category": obs["objects"][..., CAT],
        "row_features": rows(obs, coord_scale),
        "agent_features": agent(obs, coord_scale),
        "direction": obs["agent"][:, 2] % 4,
        "mask": obs["mask"].bool(),
    }
    if "roles" in obs:
        features["roles"] = obs["roles"].float()
    return {**obs, **features} if keep_raw else features


INPUTS = {"engineered": (row_features, agent_features), "raw": (raw_row_features, raw_agent_features)}
"""``inputs`` value -> (row features, agent features)."""


def is_featurized(obs: Mapping[str, Tensor]) -> bool:
    """True for the output of :func:`featurize` (the encoders then skip computing features)."""
    return "row_features" in obs
