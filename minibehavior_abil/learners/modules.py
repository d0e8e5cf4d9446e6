"""Small shared torch blocks: observation batching and the permutation-invariant object-set encoder.

The encoder reads the observation dict of architecture.md section 3.2 (``objects`` rows with the 15
``OBJECT_FEATURES`` columns, ``mask``, ``agent``, ``carrying``) plus optional per-row ``roles`` flags. Rows are
described by their category and by geometry relative to the agent, never by object names or row ids, so a model
trained with one package can be run with three.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from torch import Tensor, nn

NUM_ACTIONS = 15
"""Primitive actions ``left=0 ... drop_2=14`` (architecture.md section 1)."""
NUM_OBJECT_FEATURES = 15
"""Columns of ``objects``: category, x, y, level, width, height, carried, then 8 state bits."""
CAT, X, Y, LEVEL, WIDTH, HEIGHT, CARRIED = range(7)
STATES = slice(7, 15)
DIRECTION_VECTORS = ((1, 0), (0, 1), (-1, 0), (0, -1))
"""Unit step of each direction index: 0 = +x, 1 = +y, 2 = -x, 3 = -y."""
ROW_GEOMETRY_FEATURES = 24
"""Numeric features per row before roles (see :func:`row_features`)."""
AGENT_FEATURES = 10
"""Agent token inputs: hands-free, 4 walkable flags, nearest doorway (dx, dy, forward, right), has a doorway."""


def mlp(
    sizes: Sequence[int], activation: type[nn.Module] = nn.ReLU, final_activation: bool = False
) -> nn.Sequential:
    """Linear layers between consecutive ``sizes`` with ``activation`` in between (and optionally at the end).

    >>> mlp([4, 8, 2])
    Sequential(
      (0): Linear(in_features=4, out_features=8, bias=True)
      (1): ReLU()
      (2): Linear(in_features=8, out_features=2, bias=True)
    )
    """
    if len(sizes) < 2:
        raise ValueError(f"mlp needs at least an input and an output size, got {list(sizes)}")
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:], strict=True)):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2 or final_activation:
            layers.append(activation())
    return nn.Sequential(*layers)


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
    objects, mask, valid, agent, carrying, roles, around, doors = [], [], [], [], [], [], [], []
    for it in items:
        b, n = it["objects"].shape[:2]
        if it["objects"].shape[2] != NUM_OBJECT_FEATURES:
            raise ValueError(f"objects must have {NUM_OBJECT_FEATURES} columns, got {it['objects'].shape}")
        pad = n_max - n
        objects.append(_pad_rows(it["objects"].astype(np.int64), pad))
        mask.append(_pad_rows(it["mask"].astype(bool), pad))
        valid.append(_pad_rows(np.ones((b, n), dtype=bool), pad))
        agent.append(it["agent"].astype(np.int64).reshape(b, 3))
        carrying.append(it["carrying"].astype(np.int64).reshape(b, 1))
        r = it.get("roles", np.zeros((b, n, 0), dtype=np.float32)).astype(np.float32)
        if pad or r.shape[2] != n_roles:
            r = np.pad(r, ((0, 0), (0, pad), (0, n_roles - r.shape[2])))
        roles.append(r)
        around.append(it.get("surroundings", np.zeros((b, 4))).astype(np.int64).reshape(b, 4))
        d = it.get("doors", np.full((b, 1, 2), -1)).astype(np.int64).reshape(b, -1, 2)
        if d.shape[1] != d_max:
            d = np.pad(d, ((0, 0), (0, d_max - d.shape[1]), (0, 0)), constant_values=-1)
        doors.append(d)

    def cat(parts: list[np.ndarray]) -> np.ndarray:
        return parts[0] if len(parts) == 1 else np.concatenate(parts)

    out = {
        "objects": cat(objects),
        "mask": cat(mask),
        "valid": cat(valid),
        "agent": cat(agent),
        "carrying": cat(carrying),
        "surroundings": cat(around),
        "doors": cat(doors),
    }
    if n_roles:
        out["roles"] = np.concatenate(roles)
    return {k: torch.from_numpy(v).to(device) for k, v in out.items()}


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
    dirs = torch.tensor(DIRECTION_VECTORS, device=dx.device)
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
    dirs = torch.tensor(DIRECTION_VECTORS, device=o.device)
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


class SetAttentionBlock(nn.Module):
    """Pre-LN transformer block over a set (no positions); ``key_mask`` (B, L) hides rows as keys."""

    def __init__(self, d_model: int, n_head: int, dropout: float = 0.0) -> None:
        super().__init__()
        if d_model % n_head:
            raise ValueError(f"d_model={d_model} is not divisible by n_head={n_head}")
        self.n_head, self.dropout = n_head, dropout
        self.ln_1, self.ln_2 = nn.LayerNorm(d_model), nn.LayerNorm(d_model)
        self.qkv = nn.Linear(d_model, 3 * d_model)
        self.proj = nn.Linear(d_model, d_model)
        self.mlp = mlp([d_model, 4 * d_model, d_model], activation=nn.GELU)

    def forward(self, h: Tensor, key_mask: Tensor) -> Tensor:
        b, n, c = h.shape  # batch, set size, d_model
        q, k, v = self.qkv(self.ln_1(h)).split(c, dim=2)
        q, k, v = (
            t.view(b, n, self.n_head, c // self.n_head).transpose(1, 2) for t in (q, k, v)
        )  # (B, nh, L, hs)
        p = self.dropout if self.training else 0.0
        att = F.scaled_dot_product_attention(q, k, v, attn_mask=key_mask[:, None, None, :], dropout_p=p)
        h = h + self.proj(att.transpose(1, 2).reshape(b, n, c))
        return h + self.mlp(self.ln_2(h))


@dataclass(frozen=True)
class EncodedSet:
    """Encoder outputs: ``rows`` (B, N, D) contextual row embeddings, ``agent`` (B, D), ``pooled`` (B, D)."""

    rows: Tensor
    agent: Tensor
    pooled: Tensor


class ObjectSetEncoder(nn.Module):
    """Permutation-invariant encoder of an observation batch into one vector per observation.

    Each row is its category embedding plus an MLP of :func:`row_features` (and ``roles`` flags); the agent
    token is a direction embedding plus a hands-free flag. ``layers`` set-attention blocks mix the agent and
    the rows; then a masked attention pool (agent token as query) and a masked max over the observable rows
    are combined with the agent token into the output. Rows with ``mask`` False (padding, unobservable items)
    never act as keys, so they do not change the output; they still receive contextual embeddings.

    Args:
        num_categories: size of the category table; every ``objects[..., 0]`` must be below it.
        d_model: width of every embedding and of the output.
        num_roles: R, the number of per-row role flags read from ``obs["roles"]`` (0: none).
        layers: number of set-attention blocks.
        n_head: attention heads (divides ``d_model``).
        dropout: dropout in the attention blocks.
        coord_scale: divisor of grid distances.
    """

    def __init__(
        self,
        num_categories: int,
        d_model: int,
        num_roles: int = 0,
        layers: int = 1,
        n_head: int = 2,
        dropout: float = 0.0,
        coord_scale: float = 8.0,
    ) -> None:
        super().__init__()
        self.num_categories, self.num_roles, self.coord_scale = num_categories, num_roles, coord_scale
        self.n_head = n_head
        self.category_emb = nn.Embedding(num_categories, d_model)
        self.direction_emb = nn.Embedding(4, d_model)
        self.row_mlp = mlp([ROW_GEOMETRY_FEATURES + num_roles, d_model, d_model])
        self.agent_in = nn.Linear(AGENT_FEATURES, d_model)
        self.blocks = nn.ModuleList(SetAttentionBlock(d_model, n_head, dropout) for _ in range(layers))
        self.ln = nn.LayerNorm(d_model)
        self.pool_q, self.pool_kv = nn.Linear(d_model, d_model), nn.Linear(d_model, 2 * d_model)
        # The argument rows (ABIL operator roles) are read out directly as well: their contextual embedding and
        # their raw geometry (where the target is relative to the agent), so conditioning cannot be pooled away.
        self.out = mlp([(3 + num_roles) * d_model + num_roles * ROW_GEOMETRY_FEATURES, d_model, d_model])

    def encode(self, obs: Mapping[str, Tensor]) -> EncodedSet:
        """Encode a batch from :func:`obs_to_tensors`; see :class:`EncodedSet` for the shapes."""
        o, mask = obs["objects"], obs["mask"].bool()
        b, n, _ = o.shape
        category = o[..., CAT]
        if n and int(category.max()) >= self.num_categories:
            raise ValueError(f"category index {int(category.max())} >= num_categories={self.num_categories}")
        geometry = row_features(obs, self.coord_scale)
        feats = [geometry]
        roles = None
        if self.num_roles:
            roles = obs.get("roles")
            roles = o.new_zeros(b, n, self.num_roles, dtype=torch.float) if roles is None else roles.float()
            feats.append(roles)
        rows = self.category_emb(category) + self.row_mlp(torch.cat(feats, -1))  # (B, N, D)
        agent = self.direction_emb(obs["agent"][:, 2] % 4) + self.agent_in(
            agent_features(obs, self.coord_scale)
        )
        h = torch.cat([agent[:, None], rows], 1)  # (B, 1 + N, D); the agent token is always a valid key
        key_mask = torch.cat([mask.new_ones(b, 1), mask], 1)
        for block in self.blocks:
            h = block(h, key_mask)
        h = self.ln(h)
        agent, rows = h[:, 0], h[:, 1:]
        pooled = self._pool(h, key_mask, roles, geometry)
        return EncodedSet(rows=rows, agent=agent, pooled=pooled)

    def _pool(self, h: Tensor, key_mask: Tensor, roles: Tensor | None, geometry: Tensor) -> Tensor:
        b, n, c = h.shape
        q = self.pool_q(h[:, :1]).view(b, 1, self.n_head, c // self.n_head).transpose(1, 2)  # (B, nh, 1, hs)
        k, v = self.pool_kv(h).split(c, dim=2)
        k, v = (t.view(b, n, self.n_head, c // self.n_head).transpose(1, 2) for t in (k, v))  # (B, nh, L, hs)
        att = F.scaled_dot_product_attention(q, k, v, attn_mask=key_mask[:, None, None, :])
        att = att.transpose(1, 2).reshape(b, c)  # (B, D)
        rows, row_mask = h[:, 1:], key_mask[:, 1:, None]
        maxed = rows.masked_fill(~row_mask, float("-inf")).amax(1) if rows.shape[1] else h.new_zeros(b, c)
        maxed = torch.where(row_mask.any(1), maxed, torch.zeros_like(maxed))
        parts = [h[:, 0], att, maxed]
        if roles is not None:
            picked = roles.transpose(1, 2)  # (B, R, N)
            parts += [(picked @ rows).flatten(1), (picked @ geometry).flatten(1)]  # (B, R*D), (B, R*G)
        return self.out(torch.cat(parts, -1))

    def forward(self, obs: Mapping[str, Tensor]) -> Tensor:
        """Pooled encoding (B, d_model)."""
        return self.encode(obs).pooled


def mask_logits(logits: Tensor, action_mask: Tensor | None) -> Tensor:
    """Set logits outside ``action_mask`` (bool, (A,) or broadcastable to ``logits``) to -inf.

    >>> mask_logits(torch.zeros(1, 3), torch.tensor([True, False, True]))
    tensor([[0., -inf, 0.]])
    """
    if action_mask is None:
        return logits
    action_mask = action_mask.to(device=logits.device, dtype=torch.bool)
    if not bool(action_mask.any(-1).all()):
        raise ValueError("action_mask allows no action for some batch row")
    return logits.masked_fill(~action_mask, float("-inf"))


def combine_masks(*masks: Tensor | np.ndarray | None, device: torch.device | None = None) -> Tensor | None:
    """Logical AND of the given action masks (None entries ignored); None if all are None."""
    present = [torch.as_tensor(m, dtype=torch.bool, device=device) for m in masks if m is not None]
    if not present:
        return None
    out = present[0]
    for m in present[1:]:
        out = out & m
    return out
