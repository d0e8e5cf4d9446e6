"""Shared torch blocks: MLPs, the transformer block, the permutation-invariant object-set encoder, action masks.

The encoder reads the features of :mod:`.features` (computed on the fly from an observation batch, or once for
a whole training set); :class:`TransformerBlock` serves both the encoder (over a set, with a key mask) and the
Decision Transformer (over a sequence, causal).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from torch import Tensor, nn

from .features import AGENT_FEATURES, ROW_GEOMETRY_FEATURES, featurize, is_featurized

NUM_ACTIONS = 15
"""Primitive actions ``left=0 ... drop_2=14`` (architecture.md section 1)."""


def resolve_device(device: str | torch.device = "auto") -> torch.device:
    """Map ``"auto"`` to CUDA when available, else CPU; pass anything else to :class:`torch.device`.

    >>> resolve_device("cpu")
    device(type='cpu')
    """
    if isinstance(device, torch.device):
        return device
    if device == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(device)


def init_parameters(module: nn.Module, seed: int) -> nn.Module:
    """Re-initialise every parameter from an explicit seed (GPT-2 style), without the global torch RNG.

    Linear and Embedding weights are N(0, 0.02), biases zero, LayerNorm weight one and bias zero. Parameters
    are visited in ``named_parameters`` order, so the same architecture and seed give identical weights.
    """
    gen = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for name, param in module.named_parameters():
            leaf = name.rsplit(".", 1)[-1]
            owner = module.get_submodule(name.rsplit(".", 1)[0]) if "." in name else module
            if isinstance(owner, nn.LayerNorm):
                param.fill_(1.0 if leaf == "weight" else 0.0)
            elif leaf == "bias":
                param.zero_()
            else:
                noise = torch.randn(param.shape, generator=gen) * 0.02
                param.copy_(noise.to(param.device, param.dtype))
    return module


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


class TransformerBlock(nn.Module):
    """Pre-LN transformer block (nanoGPT's ``Block``): ``x + attn(ln(x))``, then ``x + mlp(ln(x))``.

    Over a set (no positions) pass ``key_mask`` (B, L) to hide rows as keys; over a sequence build it with
    ``causal=True``. ``dropout`` applies to the attention weights and to both residual branches. The MLP is
    ``mlp_ratio * d_model`` wide with ``activation`` (nanoGPT: 4 and GELU; the object encoder uses 2 and ReLU,
    a third of the compute of a CPU training step at the same accuracy).
    """

    def __init__(
        self,
        d_model: int,
        n_head: int,
        dropout: float = 0.0,
        causal: bool = False,
        mlp_ratio: int = 4,
        activation: type[nn.Module] = nn.GELU,
    ) -> None:
        super().__init__()
        if d_model % n_head:
            raise ValueError(f"d_model={d_model} is not divisible by n_head={n_head}")
        self.n_head, self.dropout, self.causal = n_head, dropout, causal
        self.ln_1, self.ln_2 = nn.LayerNorm(d_model), nn.LayerNorm(d_model)
        self.qkv = nn.Linear(d_model, 3 * d_model)
        self.proj = nn.Linear(d_model, d_model)
        self.mlp = mlp([d_model, mlp_ratio * d_model, d_model], activation=activation)
        self.resid_dropout = nn.Dropout(dropout)

    def forward(self, x: Tensor, key_mask: Tensor | None = None) -> Tensor:
        """``x`` (B, L, C) -> (B, L, C); ``key_mask`` bool (B, L) (True: may be attended to)."""
        b, n, c = x.shape
        q, k, v = self.qkv(self.ln_1(x)).split(c, dim=2)
        q, k, v = (t.view(b, n, self.n_head, c // self.n_head).transpose(1, 2) for t in (q, k, v))
        mask = None if key_mask is None else key_mask[:, None, None, :]
        p = self.dropout if self.training else 0.0
        y = F.scaled_dot_product_attention(q, k, v, attn_mask=mask, dropout_p=p, is_causal=self.causal)
        x = x + self.resid_dropout(self.proj(y.transpose(1, 2).reshape(b, n, c)))
        return x + self.resid_dropout(self.mlp(self.ln_2(x)))


@dataclass(frozen=True)
class EncodedSet:
    """Encoder outputs: ``rows`` (B, N, D) contextual row embeddings, ``agent`` (B, D), ``pooled`` (B, D)."""

    rows: Tensor
    agent: Tensor
    pooled: Tensor


class ObjectSetEncoder(nn.Module):
    """Permutation-invariant encoder of an observation batch into one vector per observation.

    Each row is its category embedding plus an MLP of :func:`~.features.row_features` (and ``roles`` flags); the
    agent token is a direction embedding plus a linear map of :func:`~.features.agent_features`. ``layers``
    set-attention blocks mix the agent and the rows; then a masked attention pool (agent token as query) and a
    masked max over the observable rows are combined with the agent token into the output. Rows with ``mask``
    False (padding, unobservable items) never act as keys, so they do not change the output; they still receive
    contextual embeddings.

    Args:
        num_categories: size of the category table; every ``objects[..., 0]`` must be below it.
        d_model: width of every embedding and of the output.
        num_roles: R, the number of per-row role flags read from ``obs["roles"]`` (0: none).
        layers: number of set-attention blocks.
        n_head: attention heads (divides ``d_model``).
        dropout: dropout in the attention blocks.
        coord_scale: divisor of grid distances.
        inputs: ``engineered`` or ``raw`` features (:func:`~.features.featurize`; same widths).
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
        inputs: str = "engineered",
    ) -> None:
        super().__init__()
        self.num_categories, self.num_roles, self.coord_scale = num_categories, num_roles, coord_scale
        self.inputs = inputs
        self.n_head = n_head
        self.category_emb = nn.Embedding(num_categories, d_model)
        self.direction_emb = nn.Embedding(4, d_model)
        self.row_mlp = mlp([ROW_GEOMETRY_FEATURES + num_roles, d_model, d_model])
        self.agent_in = nn.Linear(AGENT_FEATURES, d_model)
        self.blocks = nn.ModuleList(
            TransformerBlock(d_model, n_head, dropout, mlp_ratio=2, activation=nn.ReLU) for _ in range(layers)
        )
        self.ln = nn.LayerNorm(d_model)
        self.pool_q, self.pool_kv = nn.Linear(d_model, d_model), nn.Linear(d_model, 2 * d_model)
        # The argument rows (ABIL operator roles) are read out directly as well: their contextual embedding and
        # their raw geometry (where the target is relative to the agent), so conditioning cannot be pooled away.
        self.out = mlp([(3 + num_roles) * d_model + num_roles * ROW_GEOMETRY_FEATURES, d_model, d_model])

    def featurize(self, obs: Mapping[str, Tensor], keep_raw: bool = False) -> dict[str, Tensor]:
        """:func:`~.features.featurize` with this encoder's scale, after checking the category indices."""
        category = obs["objects"][..., 0]
        if category.numel() and int(category.max()) >= self.num_categories:
            raise ValueError(f"category index {int(category.max())} >= num_categories={self.num_categories}")
        return featurize(obs, self.coord_scale, keep_raw, self.inputs)

    def encode(self, obs: Mapping[str, Tensor]) -> EncodedSet:
        """Encode a batch from :func:`~.features.obs_to_tensors` or its :meth:`featurize`d form."""
        f = obs if is_featurized(obs) else self.featurize(obs)
        mask, geometry = f["mask"], f["row_features"]
        b, n = mask.shape
        roles = None
        row_inputs = geometry
        if self.num_roles:
            roles = f.get("roles")
            roles = geometry.new_zeros(b, n, self.num_roles) if roles is None else roles
            row_inputs = torch.cat([geometry, roles], -1)
        rows = self.category_emb(f["category"]) + self.row_mlp(row_inputs)  # (B, N, D)
        agent = self.direction_emb(f["direction"]) + self.agent_in(f["agent_features"])
        h = torch.cat([agent[:, None], rows], 1)  # (B, 1 + N, D); the agent token is always a valid key
        key_mask = torch.cat([mask.new_ones(b, 1), mask], 1)
        for block in self.blocks:
            h = block(h, key_mask)
        h = self.ln(h)
        pooled = self._pool(h, key_mask, roles, geometry)
        return EncodedSet(rows=h[:, 1:], agent=h[:, 0], pooled=pooled)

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
