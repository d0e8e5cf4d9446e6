"""Perception f: observation tensors -> probabilities of a list of ground atoms.

An atom is an index triple ``(predicate, arg0 row, arg1 row)`` with -1 for unused arguments, so one network
serves any number of objects. Perception is *argument-local* (design D8'): an atom's probability is a function
of its argument rows only, never of the other objects. Each row is embedded on its own (category embedding
plus an MLP of its agent-relative geometry and state bits, :func:`~minibehavior_abil.learners.features.row_features`);
predicates of arity 0 (``handsfree``) read the agent token, arity 1 the argument's row embedding, arity 2 both
rows plus explicit pair geometry (offsets, footprint gaps, overlap, adjacency, level difference). There is no
attention across rows and no pooled context, so an object's atoms do not change when other objects are added
or removed: a model trained with one package grounds three. Relations to the agent (``inreach``, ``inhand``)
are read from the row, whose geometry is relative to the agent. Inputs are categories, geometry and state
bits only: no object names or ids. f is trained without symbol labels on abduced targets
(:mod:`.abduction`), through :func:`fit_perception` (epochs with early stopping on held-out demonstrations).

The module reads top to bottom: the pair head's explicit inputs (:func:`pair_features`, :func:`same_category`,
:func:`shared_factors`: BabyAI's colour), :class:`PerceptionConfig` and :class:`PerceptionNet`, the loss and
abduced targets, :func:`fit_perception`, building the network from the knowledge base's vocabulary
(:class:`PerceptionVocabulary`, :func:`make_perception`), and its outputs on stacked states without gradients
(:func:`predict_atoms`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import torch
import torch.nn.functional as F
from pydantic.dataclasses import dataclass as pydantic_dataclass
from torch import Tensor, nn

from minibehavior_abil.learners.abil.symbolic import PREDICATES, SymbolicModel
from minibehavior_abil.learners.base import LearnerConfig, ProgressFn
from minibehavior_abil.learners.features import (
    AGENT_FEATURES,
    CARRIED,
    CAT,
    HEIGHT,
    LEVEL,
    ROW_GEOMETRY_FEATURES,
    WIDTH,
    X,
    Y,
    featurize,
    index_obs,
    is_featurized,
    obs_to_tensors,
)
from minibehavior_abil.learners.fitting import TrainingCurve, fit_epochs
from minibehavior_abil.learners.modules import init_parameters, mlp
from minibehavior_abil.learners.settings import STRICT
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY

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


@pydantic_dataclass(frozen=True, config=STRICT)
class PerceptionConfig(LearnerConfig):
    """Hyperparameters of the perception network and of one fitting phase (one abduction round); the shared
    ones (widths, optimiser, the epoch budget) are :class:`~minibehavior_abil.learners.base.LearnerConfig`'s."""

    loss: Literal["bce", "mse"] = "bce"
    """``bce`` (binary cross-entropy) or ``mse`` (squared error, the abduction objective itself)."""


UNSHARED_LOGIT = 20.0
"""With category factors, a static pair atom whose rows share neither category nor factor has logit -this."""


class PerceptionNet(nn.Module):
    """Probabilities of ground atoms from observation tensors, each from its own arguments only.

    Args:
        config: the hyperparameters.
        predicate_arity: arity (0, 1 or 2) of every predicate, indexed by predicate index.
        coord_scale: divisor of grid distances in the row and pair geometry.
        same_category: the pair head also reads whether its two rows have the same category (off for
            Mini-BEHAVIOR; BabyAI's description rows carry the category of the object they describe, so
            "this object is the described one" becomes one input rather than a table over category pairs).
        static: indices of the predicates fixed for a whole episode (the domain's ``static``): their atoms
            read the rows' categories only (no geometry, no state), so a fact that cannot change is not
            learned from where the agent happened to stand (BabyAI's target tends to be the nearest object).
        category_factors: per factor shared across categories, its value per category index (0: none; the
            domain's symbols say; BabyAI: colour, kind). The pair head reads one more column per factor: whether
            its two rows share a nonzero value, so "the key has the colour of the described door" is one input.
            Declaring factors also declares that a static relation between two rows holds *through* what they
            share: a static pair atom whose rows share neither their category nor any factor is false
            (logit ``-UNSHARED_LOGIT``). Without it a relation seen only on positives (BabyAI's compositional
            split trains ``fits`` on a held key, which always fits) is learned as "any key fits any door".
    """

    arity: Tensor
    local_index: Tensor
    static: Tensor
    factor_table: Tensor

    def __init__(
        self,
        config: PerceptionConfig,
        predicate_arity: Sequence[int],
        coord_scale: float = 8.0,
        same_category: bool = False,
        static: Sequence[int] = (),
        category_factors: Sequence[Sequence[int]] = (),
    ) -> None:
        super().__init__()
        if any(a not in (0, 1, 2) for a in predicate_arity):
            raise ValueError(f"predicate arities must be 0, 1 or 2, got {list(predicate_arity)}")
        self.config, self.predicate_arity = config, tuple(int(a) for a in predicate_arity)
        self.coord_scale, self.same_category = coord_scale, same_category
        self.category_factors = tuple(tuple(int(v) for v in f) for f in category_factors)
        # columns after the geometry: same category, then one per factor (all read categories only)
        self.category_columns = int(same_category) + len(self.category_factors)
        d = config.d_model
        self.category_emb = nn.Embedding(config.num_categories, d)
        self.row_mlp = mlp([ROW_GEOMETRY_FEATURES, d, d])
        self.direction_emb = nn.Embedding(4, d)
        self.agent_in = nn.Linear(AGENT_FEATURES, d)
        # per-token normalisation (each row and the agent on its own), so the heads see unit-scale inputs
        self.row_norm, self.agent_norm = nn.LayerNorm(d), nn.LayerNorm(d)
        counts = [self.predicate_arity.count(k) for k in range(3)]
        # column of each predicate inside the head of its arity
        local = [self.predicate_arity[:p].count(a) for p, a in enumerate(self.predicate_arity)]
        self.register_buffer("arity", torch.tensor(self.predicate_arity, dtype=torch.long), persistent=False)
        self.register_buffer("local_index", torch.tensor(local, dtype=torch.long), persistent=False)
        fixed = torch.zeros(len(self.predicate_arity), dtype=torch.bool)
        fixed[list(static)] = True
        self.register_buffer("static", fixed, persistent=False)
        table = torch.tensor(self.category_factors or ((),), dtype=torch.long)[: len(self.category_factors)]
        self.register_buffer("factor_table", table, persistent=False)
        self.heads = nn.ModuleList(
            [
                mlp([d, d, max(counts[0], 1)]),
                mlp([d, d, max(counts[1], 1)]),
                mlp([2 * d + PAIR_FEATURES + self.category_columns, d, max(counts[2], 1)]),
            ]
        )
        init_parameters(self, config.seed)

    def check_atoms(self, atoms: Tensor, num_rows: int) -> None:
        """Raise ValueError unless ``atoms`` (A, 3) match the predicate arities and the row count."""
        if atoms.ndim != 2 or atoms.shape[1] != 3:
            raise ValueError(f"atoms must be (A, 3) = (predicate, arg0, arg1), got {tuple(atoms.shape)}")
        pred, args = atoms[:, 0], atoms[:, 1:]
        if ((pred < 0) | (pred >= len(self.predicate_arity))).any():
            raise ValueError(f"predicate index out of range [0, {len(self.predicate_arity)})")
        arity = self.arity[pred]
        used = torch.arange(2, device=atoms.device)[None] < arity[:, None]  # (A, 2)
        if (used & ((args < 0) | (args >= num_rows))).any() or (~used & (args != -1)).any():
            raise ValueError(
                f"atom arguments must be row indices in [0, {num_rows}) where used and -1 elsewhere"
            )

    def featurize(self, obs: Mapping[str, Tensor]) -> dict[str, Tensor]:
        """The raw tensors plus their :func:`~..features.featurize`d form, after checking the categories."""
        category = obs["objects"][..., CAT]
        if category.numel() and int(category.max()) >= self.config.num_categories:
            raise ValueError(
                f"category index {int(category.max())} >= num_categories={self.config.num_categories}"
            )
        return featurize(obs, self.coord_scale, keep_raw=True, inputs=self.config.inputs)

    def _features(self, obs: Mapping[str, Tensor]) -> Mapping[str, Tensor]:
        return obs if is_featurized(obs) else self.featurize(obs)

    def embed_rows(self, obs: Mapping[str, Tensor]) -> Tensor:
        """One embedding per row (B, N, D), each from that row's own features (no mixing across rows)."""
        f = self._features(obs)
        return self.row_norm(self.category_emb(f["category"]) + self.row_mlp(f["row_features"]))

    def embed_agent(self, obs: Mapping[str, Tensor]) -> Tensor:
        """The agent token (B, D): direction, hands free, walkable cells around, nearest doorway."""
        f = self._features(obs)
        return self.agent_norm(self.direction_emb(f["direction"]) + self.agent_in(f["agent_features"]))

    def logits(self, obs: Mapping[str, Tensor], atoms: Tensor) -> Tensor:
        """Logits (B, A) of the atoms (see :meth:`forward`)."""
        obs = self._features(obs)
        atoms = atoms.to(obs["objects"].device).long()
        self.check_atoms(atoms, obs["objects"].shape[1])
        b, a = obs["objects"].shape[0], atoms.shape[0]
        pred, arg0, arg1 = atoms[:, 0], atoms[:, 1].clamp(min=0), atoms[:, 2].clamp(min=0)
        arity, column = self.arity[pred], self.local_index[pred]
        rows = self.embed_rows(obs) if bool((arity > 0).any()) else None
        static = self.static[pred]
        out = torch.zeros(b, a, device=obs["objects"].device)
        for k, head in enumerate(self.heads):
            for fixed in (False, True):
                sel = torch.nonzero((arity == k) & (static == fixed)).squeeze(1)
                if len(sel) == 0:
                    continue
                x = self._head_inputs(
                    k, obs, self._category_rows(obs) if fixed else rows, arg0[sel], arg1[sel]
                )
                if fixed and k == 2:  # a static atom reads no geometry (the category columns stay)
                    d = self.config.d_model
                    x[..., 2 * d : 2 * d + PAIR_FEATURES] = 0
                logit = head(x).gather(-1, column[sel][None, :, None].expand(b, -1, 1)).squeeze(-1)
                if fixed and k == 2 and self.category_factors:
                    logit = logit.masked_fill(~self._share(x), -UNSHARED_LOGIT)
                out[:, sel] = logit
        return out

    def _share(self, x: Tensor) -> Tensor:
        """bool (B, A_2): whether the pairs of pair-head inputs ``x`` share their category or a factor."""
        return (x[..., x.shape[-1] - self.category_columns :] > 0).any(-1)

    def _category_rows(self, obs: Mapping[str, Tensor]) -> Tensor:
        """Row embeddings (B, N, D) from the category alone (the atoms of static predicates)."""
        return self.row_norm(self.category_emb(self._features(obs)["category"]))

    def _head_inputs(
        self, k: int, obs: Mapping[str, Tensor], rows: Tensor | None, arg0: Tensor, arg1: Tensor
    ) -> Tensor:
        """Inputs of the arity-``k`` head for atoms with argument rows ``arg0``, ``arg1`` (A_k,)."""
        if k == 0:
            return self.embed_agent(obs)[:, None].expand(-1, len(arg0), -1)  # (B, A_0, D)
        assert rows is not None
        if k == 1:
            return rows[:, arg0]
        pair = pair_features(obs["objects"], obs["mask"], arg0, arg1, self.coord_scale)
        if self.same_category:
            pair = torch.cat([pair, same_category(obs["objects"], obs["mask"], arg0, arg1)], -1)
        if self.category_factors:
            factors = shared_factors(obs["objects"], obs["mask"], arg0, arg1, self.factor_table)
            pair = torch.cat([pair, factors], -1)
        return torch.cat([rows[:, arg0], rows[:, arg1], pair], -1)

    def forward(self, obs: Mapping[str, Tensor], atoms: Tensor) -> Tensor:
        """Probabilities (B, A) in [0, 1] of ``atoms`` (A, 3) = (predicate, arg0 row or -1, arg1 row or -1)."""
        return torch.sigmoid(self.logits(obs, atoms))


def perception_loss(
    net: PerceptionNet,
    obs: Mapping[str, Tensor],
    atoms: Tensor,
    targets: Tensor,
    weights: Tensor | None = None,
    kind: str = "bce",
) -> Tensor:
    """Weighted mean loss of f on ``targets`` (B, A) in [0, 1]; ``weights`` (B, A) or (A,) >= 0 (0 = ignore)."""
    logits = net.logits(obs, atoms)
    targets = targets.to(logits)
    if kind == "bce":
        per_atom = F.binary_cross_entropy_with_logits(logits, targets, reduction="none")
    elif kind == "mse":
        per_atom = (torch.sigmoid(logits) - targets) ** 2
    else:
        raise ValueError(f"unknown perception loss {kind!r}; choose 'bce' or 'mse'")
    w = torch.ones_like(per_atom) if weights is None else weights.to(per_atom).expand_as(per_atom)
    return (w * per_atom).sum() / w.sum().clamp(min=1e-8)


@dataclass(frozen=True)
class AtomTargets:
    """Perception's samples: featurized states (``keep_raw``) and their atom targets (a ``Samples`` set)."""

    features: dict[str, Tensor]
    """``net.featurize(obs)`` of M states (raw tensors and features)."""
    targets: Tensor
    """(M, A) labels in [0, 1] (e.g. the abduced truth values)."""
    weights: Tensor | None = None
    """Optional (M, A) per-atom weights (0 where the abduced state leaves the atom free)."""

    def __len__(self) -> int:
        return len(self.targets)

    def batch(self, index: Tensor) -> tuple[dict[str, Tensor], Tensor, Tensor | None]:
        """Features, targets and weights of states ``index``."""
        index = index.to(self.targets.device)
        weights = None if self.weights is None else self.weights[index]
        return index_obs(self.features, index), self.targets[index], weights


def atom_targets(
    net: PerceptionNet, obs: Mapping[str, Tensor], targets: Tensor, weights: Tensor | None = None
) -> AtomTargets:
    """:class:`AtomTargets` of raw observation tensors (M, ...), featurized once for ``net``."""
    device = next(net.parameters()).device
    features = net.featurize({k: v.to(device) for k, v in obs.items()})
    weights = None if weights is None else weights.to(device).expand_as(targets)
    return AtomTargets(features, targets.to(device), weights)


def fit_perception(
    net: PerceptionNet,
    train: AtomTargets,
    heldout: AtomTargets | None,
    atoms: Tensor,
    progress: ProgressFn | None = None,
    seed: int | None = None,
    stage: str = "perception",
    span: tuple[float, float] = (0.0, 1.0),
) -> TrainingCurve:
    """One fitting phase of f with ``net.config``'s epoch budget, early-stopped on ``heldout``.

    Args:
        net: the perception network (its config gives the budget, batch size, optimiser and loss).
        train, heldout: samples from :func:`atom_targets` (held-out: the states of held-out demonstrations).
        atoms: (A, 3) atom index triples.
        progress, stage, span: reporting, see :func:`~minibehavior_abil.learners.fitting.fit_epochs`.
        seed: overrides ``net.config.seed`` for the sample order (use a different seed per abduction round).
    """
    cfg = net.config
    atoms = atoms.to(next(net.parameters()).device)
    net.check_atoms(atoms.long(), train.features["objects"].shape[1])

    def loss_fn(model: PerceptionNet, batch: tuple) -> Tensor:
        return perception_loss(model, batch[0], atoms, batch[1], batch[2], cfg.loss)

    return fit_epochs(net, train, heldout, loss_fn, cfg, stage, progress, seed=seed, span=span)


@dataclass(frozen=True)
class PerceptionVocabulary:
    """What a perception net's heads are sized by; the knowledge base's domain decides it
    (:meth:`of`), the default is Mini-BEHAVIOR's."""

    arity: tuple[int, ...] | None = None
    """Arity (0, 1 or 2) of every predicate, by predicate index (``None``: Mini-BEHAVIOR's predicates)."""
    same_category: bool = False
    """Whether the pair head reads a same-category column (BabyAI's description rows)."""
    static: tuple[int, ...] = ()
    """Indices of the predicates fixed for a whole episode (read from categories only)."""
    category_factors: tuple[tuple[int, ...], ...] = ()
    """Per factor shared across categories (BabyAI: colour, kind), its value per category index."""

    @classmethod
    def of(cls, model: SymbolicModel) -> PerceptionVocabulary:
        """The vocabulary of ``model``'s domain."""
        static = tuple(i for i, p in enumerate(model.predicates) if p in model.static_predicates)
        factors = tuple(tuple(int(v) for v in f) for f in model.category_factors)
        return cls(tuple(model.predicate_arity), bool(model.same_category), static, factors)

    def to_meta(self) -> dict[str, Any]:
        """JSON-like checkpoint metadata (the keys checkpoints have always used)."""
        return {
            "predicate_arity": list(self.arity) if self.arity else None,
            "same_category": self.same_category,
            "static_indices": list(self.static),
            "category_factors": [list(f) for f in self.category_factors],
        }

    @classmethod
    def from_meta(cls, meta: Mapping[str, Any]) -> PerceptionVocabulary:
        """The vocabulary :meth:`to_meta` wrote (missing keys: the defaults, as older checkpoints have)."""
        arity = meta.get("predicate_arity")
        return cls(
            tuple(arity) if arity else None,
            bool(meta.get("same_category", False)),
            tuple(meta.get("static_indices") or ()),
            tuple(tuple(f) for f in meta.get("category_factors") or ()),
        )


def make_perception(
    config, device: torch.device | str, vocabulary: PerceptionVocabulary = PerceptionVocabulary()
) -> PerceptionNet:
    """A perception net sized by the ABIL config (its budget: ``perception_max_epochs`` per round) and the
    ``vocabulary`` (one head column per predicate, the pair head's category columns, the static predicates)."""
    shared = {f.name: getattr(config, f.name) for f in dataclasses.fields(LearnerConfig)}
    cfg = PerceptionConfig(**{**shared, "max_epochs": config.perception_max_epochs, "device": str(device)})
    v = vocabulary
    arity = [PREDICATE_ARITY[p] for p in PREDICATES] if v.arity is None else list(v.arity)
    net = PerceptionNet(
        cfg, arity, same_category=v.same_category, static=v.static, category_factors=v.category_factors
    )
    return net.to(device)


def stack_states(episodes: Sequence) -> dict[str, np.ndarray]:
    """Every state of every episode (T + 1 rows each), concatenated."""
    keys = episodes[0].observations.keys()
    return {k: np.concatenate([np.asarray(ep.observations[k]) for ep in episodes]) for k in keys}


@torch.no_grad()
def predict_atoms(
    net: PerceptionNet, obs: dict[str, np.ndarray], atom_index: np.ndarray, device
) -> np.ndarray:
    """f's probabilities (M, A) for M stacked states, in chunks."""
    atoms = torch.as_tensor(atom_index, device=device)
    n = len(obs["objects"])
    out = []
    for start in range(0, n, 512):
        chunk = {k: v[start : start + 512] for k, v in obs.items()}
        out.append(net(obs_to_tensors(chunk, device), atoms).cpu().numpy())
    return np.concatenate(out) if out else np.zeros((0, len(atom_index)))


@torch.no_grad()
def predict_featurized(
    net: PerceptionNet, features: dict[str, torch.Tensor], atoms: torch.Tensor
) -> np.ndarray:
    """f's probabilities (M, A) for states already featurized by ``net.featurize`` (training)."""
    net.eval()
    n = len(features["mask"])
    out = [
        net(index_obs(features, torch.arange(i, min(n, i + 2048))), atoms).cpu().numpy()
        for i in range(0, n, 2048)
    ]
    return np.concatenate(out) if out else np.zeros((0, len(atoms)))
