"""Decision Transformer (Chen et al. 2021, arXiv 2106.01345), nanoGPT-sized and written in this repo.

Each timestep contributes three tokens, (return-to-go, state, action), each plus a timestep embedding; a causal
GPT over the 3K tokens of a K-step context predicts a_t from the hidden state of the s_t token. States are
encoded by the shared :class:`~.modules.ObjectSetEncoder`; the blocks are :class:`~.modules.TransformerBlock`
(causal). Reads top to bottom: :class:`DTConfig`, the network, the training data (K-step windows,
:func:`build_windows`), :func:`train_dt`, inference (:class:`DTContext`, a rolling context per episode, episodes
batched in lockstep), the :class:`DTLearner` entry point and checkpoints. The token layout follows kzl's
``models/decision_transformer.py``; attention, MLP and Block follow nanoGPT's ``model.py``
(https://github.com/karpathy/nanoGPT/blob/master/model.py). Windows shorter than K are padded on the
*right*, so a causal mask alone keeps padding out of every real token's view and no attention mask is needed.
ABIL-DT reuses :class:`DecisionTransformer` as a per-operator head (``num_roles``, ``action_mask``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from pydantic.dataclasses import dataclass as pydantic_dataclass
from torch import Tensor, nn

from minibehavior_abil.learners.action_set import allowed_actions, mask_from_meta, mask_meta
from minibehavior_abil.learners.base import EpisodeLike, LearnerConfig, ProgressFn
from minibehavior_abil.learners.checkpoints import load_checkpoint, load_model, save_model
from minibehavior_abil.learners.features import index_obs, obs_to_tensors
from minibehavior_abil.learners.fitting import TrainingCurve, fit_epochs, holdout_split, training_config
from minibehavior_abil.learners.modules import (
    NUM_ACTIONS,
    ObjectSetEncoder,
    TransformerBlock,
    combine_masks,
    init_parameters,
    mask_logits,
    resolve_device,
)
from minibehavior_abil.learners.settings import STRICT, Count, Depth, LearningRate, NonNegative, Share
from minibehavior_abil.learners.switches import ActionSet


@pydantic_dataclass(frozen=True, config=STRICT)
class DTConfig(LearnerConfig):
    """Hyperparameters of the Decision Transformer (the shared ones are :class:`~.base.LearnerConfig`'s)."""

    n_layer: Depth = 2
    """Transformer blocks."""
    context: Count = 10
    """K, timesteps per context window (3K tokens)."""
    dropout: Share = 0.1
    """Dropout on embeddings, attention and MLP outputs."""
    max_timestep: Count = 256
    """Size of the timestep embedding table; later timesteps share the last entry."""
    encoder_layers: Depth = 0
    """Set-attention blocks in the state encoder (0: rows pooled without interacting). 0 by default, as for BC:
    a block made training slower without more validation success (benchmarks/README.md, "Learner configs")."""
    target_return: float = 1.0
    """Return-to-go given at inference (1.0 = ask for success)."""
    lr: LearningRate = 1e-3
    """AdamW learning rate."""
    weight_decay: NonNegative = 1e-4
    """AdamW weight decay on weight matrices."""
    batch_size: Count = 64
    """Context windows per minibatch."""
    action_set: ActionSet = "all"
    """The actions the DT chooses among (a switch to the paper's, :mod:`.switches`): ``all`` 15 primitives, or
    ``paper``, the task's subset that the paper's DT script allowed (:mod:`.action_set`). ``all`` by default:
    a subset is knowledge of the task that the other learners are not given."""


class DecisionTransformer(nn.Module):
    """(R, s, a) tokens -> causal GPT -> action logits read at the state tokens.

    Args:
        config: the hyperparameters.
        num_actions: size of the action space (15 primitives).
        num_roles: per-row role flags in ``obs["roles"]`` (ABIL operator arguments; 0 for plain DT).
    """

    def __init__(self, config: DTConfig, num_actions: int = NUM_ACTIONS, num_roles: int = 0) -> None:
        super().__init__()
        self.config, self.num_actions, self.num_roles = config, num_actions, num_roles
        d = config.d_model
        self.state_emb = ObjectSetEncoder(
            config.num_categories,
            d,
            num_roles=num_roles,
            layers=config.encoder_layers,
            n_head=config.n_head,
            inputs=config.inputs,
        )
        self.return_emb = nn.Linear(1, d)
        self.action_emb = nn.Embedding(num_actions, d)
        self.timestep_emb = nn.Embedding(config.max_timestep, d)
        self.ln_in, self.drop = nn.LayerNorm(d), nn.Dropout(config.dropout)
        self.blocks = nn.ModuleList(
            TransformerBlock(d, config.n_head, config.dropout, causal=True) for _ in range(config.n_layer)
        )
        self.ln_f = nn.LayerNorm(d)
        self.action_head = nn.Linear(d, num_actions)
        init_parameters(self, config.seed)

    def forward(
        self,
        obs: Mapping[str, Tensor],
        rtg: Tensor,
        actions: Tensor,
        timesteps: Tensor,
        action_mask: Tensor | None = None,
    ) -> Tensor:
        """Action logits (B, K, num_actions) for a batch of K-step windows.

        Args:
            obs: observation tensors whose leading axes are (B, K), e.g. ``objects`` (B, K, N, F).
            rtg: float (B, K) returns-to-go; actions: long (B, K) (the last one may be any placeholder:
                the state token at t never sees a_t); timesteps: long (B, K) episode step numbers.
            action_mask: optional bool (A,) or (B, K, A) subset; logits outside it are -inf.
        """
        b, k = actions.shape
        flat = {key: v.flatten(0, 1) for key, v in obs.items()}  # (B*K, ...)
        return self.forward_embedded(
            self.state_emb(flat).view(b, k, -1), rtg, actions, timesteps, action_mask
        )

    def forward_embedded(
        self,
        states: Tensor,
        rtg: Tensor,
        actions: Tensor,
        timesteps: Tensor,
        action_mask: Tensor | None = None,
    ) -> Tensor:
        """:meth:`forward` from already encoded states (B, K, C): inference encodes each state only once."""
        b, k = actions.shape
        time = self.timestep_emb(timesteps.clamp(0, self.config.max_timestep - 1))  # (B, K, C)
        s = states + time  # (B, K, C)
        r = self.return_emb(rtg[..., None].float()) + time  # (B, K, C)
        a = self.action_emb(actions) + time  # (B, K, C)
        x = torch.stack([r, s, a], dim=2).view(b, 3 * k, -1)  # (B, 3K, C): R_0, s_0, a_0, R_1, ...
        x = self.drop(self.ln_in(x))
        for block in self.blocks:
            x = block(x)
        x = self.ln_f(x).view(b, k, 3, -1)  # (B, K, 3, C)
        return mask_logits(self.action_head(x[:, :, 1]), action_mask)  # (B, K, A) from the state tokens


@dataclass(frozen=True)
class DTWindows:
    """Training windows: a flat state table and (W, K) indices into it; padding sits at the right end."""

    obs: dict[str, Tensor]
    """Observation tensors of every state of every episode, (M, ...)."""
    state_index: Tensor
    """long (W, K): row of ``obs`` per window step (0 on padding)."""
    actions: Tensor
    """long (W, K) demonstrated actions (0 on padding)."""
    rtg: Tensor
    """float (W, K) return-to-go: the episode's remaining (success) return from that step."""
    timesteps: Tensor
    """long (W, K) step number within the episode."""
    mask: Tensor
    """bool (W, K): True on real steps."""
    start: Tensor
    """long (W,): the step within its episode at which each window starts."""

    def __len__(self) -> int:
        return len(self.state_index)

    def batch(self, index: Tensor) -> tuple[dict[str, Tensor], Tensor, Tensor, Tensor, Tensor]:
        """``(obs (B, L, ...), rtg, actions, timesteps, mask)`` for windows ``index`` (B,), cut to the L <= K
        steps of the longest window among them.

        Why the cut: padding sits at the right end and the transformer is causal, so steps after every window's
        last real one change no real step's output; ABIL's operator segments are often shorter than K, and
        their batches would otherwise be mostly padding.
        """
        index = index.to(self.mask.device)
        mask = self.mask[index]
        # one past the last real step (steps left out of the loss, outside an action set, may precede it)
        last = (mask * torch.arange(1, mask.shape[1] + 1, device=mask.device)).amax(1) if len(index) else None
        length = max(1, int(last.max())) if last is not None else self.mask.shape[1]
        cut = slice(0, length)
        pick = (self.rtg[index, cut], self.actions[index, cut], self.timesteps[index, cut], mask[:, cut])
        return (index_obs(self.obs, self.state_index[index, cut]), *pick)

    def every(self, stride: int) -> DTWindows:
        """The windows starting at steps 0, ``stride``, 2 ``stride``, ... of each episode (with ``stride`` = K:
        about one window per state, none overlapping; every episode keeps its first window, however short).

        Why per episode: every ``stride``-th window of the whole table would drop whole episodes shorter than
        ``stride`` (one window each); ABIL's operator segments are mostly shorter than K, so the held-out loss
        that early-stops an operator head would be measured on one or two segments.
        """
        keep = torch.nonzero(self.start % stride == 0).squeeze(1)
        names = ("state_index", "actions", "rtg", "timesteps", "mask", "start")
        return replace(self, **{name: getattr(self, name)[keep] for name in names})


def build_windows(
    episodes: Sequence[EpisodeLike], context: int, device: torch.device | str | None = None
) -> DTWindows:
    """Cut every episode into K-step windows starting at each step 0 .. max(0, T - K).

    Each episode provides ``observations`` (T or T + 1 rows; the final observation is dropped), ``actions``
    (T,) and ``rewards`` (T,); an optional ``timesteps`` attribute (T,) overrides ``arange(T)`` (ABIL
    segments that start mid-episode). RTG at step t is ``rewards[t:].sum()``. Windows of episodes shorter
    than K are right-padded with ``mask`` False.
    """
    obs, index, actions, rtg, steps, mask, starts = [], [], [], [], [], [], []
    offset, ramp = 0, np.arange(context)
    for ep in episodes:
        t = len(ep.actions)
        if t == 0:
            continue
        obs.append({key: np.asarray(v)[:t] for key, v in ep.observations.items()})
        ep_rtg = np.cumsum(np.asarray(ep.rewards, dtype=np.float32)[::-1])[::-1]
        ep_steps = np.asarray(ep.timesteps) if hasattr(ep, "timesteps") else np.arange(t)
        pos = np.arange(max(1, t - context + 1))[:, None] + ramp  # (W_ep, K) step within the episode
        real = pos < t
        pos = np.where(real, pos, 0)
        index.append(np.where(real, offset + pos, 0))
        actions.append(np.where(real, np.asarray(ep.actions, dtype=np.int64)[pos], 0))
        rtg.append(np.where(real, ep_rtg[pos], 0.0).astype(np.float32))
        steps.append(np.where(real, ep_steps[pos], 0).astype(np.int64))
        mask.append(real)
        starts.append(pos[:, 0])
        offset += t
    if not obs:
        raise ValueError("no non-empty episodes to build windows from")

    def cat(parts: list[np.ndarray]) -> Tensor:
        return torch.from_numpy(np.concatenate(parts)).to(device)

    tables = (cat(index), cat(actions), cat(rtg), cat(steps), cat(mask))
    return DTWindows(obs_to_tensors(obs, device), *tables, start=cat(starts))


def within(windows: DTWindows, allowed: Tensor) -> DTWindows:
    """``windows`` with the steps whose demonstrated action lies outside ``allowed`` left out of the loss (their
    action still conditions the later steps); a window left with no step in the loss is dropped."""
    mask = windows.mask & allowed[windows.actions]
    keep = torch.nonzero(mask.any(1)).squeeze(1)
    names = ("state_index", "actions", "rtg", "timesteps", "start")
    return replace(windows, mask=mask[keep], **{name: getattr(windows, name)[keep] for name in names})


def featurized_windows(windows: DTWindows, encoder: ObjectSetEncoder) -> DTWindows:
    """``windows`` with its state table replaced by ``encoder.featurize`` of it (computed once for training)."""
    return replace(windows, obs=encoder.featurize(windows.obs))


def train_dt(
    model: DecisionTransformer,
    train: DTWindows,
    heldout: DTWindows | None = None,
    action_mask: Tensor | None = None,
    progress: ProgressFn | None = None,
    stage: str = "dt",
    span: tuple[float, float] = (0.0, 1.0),
) -> TrainingCurve:
    """Fit ``model`` by cross-entropy on every real window step, with ``model.config``'s epoch budget.

    The windows' states are featurized once here. Windows start at every step, so each state sits in K of
    them: an epoch is ``len(train) / K`` random windows (about one visit per state, as for BC), and the held-out
    loss is measured on every K-th held-out window. ``heldout`` windows come from held-out episodes.
    """
    device = next(model.parameters()).device
    if action_mask is not None:
        action_mask = action_mask.to(device)
        for part in (train, heldout):
            if part is not None and not bool(action_mask[part.actions[part.mask].to(device)].all()):
                raise ValueError("some demonstrated actions lie outside action_mask")
    train = featurized_windows(train, model.state_emb)
    context = model.config.context
    heldout = featurized_windows(heldout.every(context), model.state_emb) if heldout is not None else None

    def loss_fn(net: nn.Module, batch: tuple) -> Tensor:
        obs, rtg, actions, steps, mask = batch
        logits = net(obs, rtg, actions, steps, action_mask)  # (B, K, A)
        return F.cross_entropy(logits[mask], actions[mask])

    per_epoch = -(-len(train) // context)
    return fit_epochs(
        model, train, heldout, loss_fn, model.config, stage, progress, span=span, samples_per_epoch=per_epoch
    )


class DTContext:
    """Greedy inference for one episode with a rolling K-step context (a :class:`~.base.Policy`).

    The return-to-go stays at ``target_return``: rewards are 0 until the episode succeeds and ends.

    Args:
        model: a trained :class:`DecisionTransformer`.
        target_return: the RTG to condition on (default ``model.config.target_return``).
        action_mask: optional bool (A,) subset always applied (ABIL operator heads).
        curves: the training curves (``diagnostics["curves"]``).
    """

    def __init__(
        self,
        model: DecisionTransformer,
        target_return: float | None = None,
        action_mask: Tensor | None = None,
        curves: Sequence[dict] | None = None,
    ) -> None:
        self.model, self.action_mask = model.eval(), action_mask
        self.device = next(model.parameters()).device
        self.target_return = model.config.target_return if target_return is None else target_return
        self.diagnostics: dict[str, object] = {"curves": list(curves)} if curves else {}
        self.reset()

    def reset(self, task: object | None = None) -> None:
        """Start a new episode: clear the context and the step counter."""
        self.reset_many(task, 1)

    def reset_many(self, task: object | None, count: int) -> None:
        """Start ``count`` episodes evaluated in lockstep (one context each)."""
        self._slots = [DTState() for _ in range(count)]

    @property
    def _states(self) -> list[Tensor]:
        return self._slots[0].states

    @property
    def _t(self) -> int:
        return self._slots[0].t

    def act(
        self, obs: dict, info: dict | None = None, legal_action_mask: Tensor | np.ndarray | None = None
    ) -> int:
        """Append ``obs`` to the context and return the arg-max action (within the masks)."""
        return self.step([self._slots[0]], [obs], [legal_action_mask])[0]

    def act_many(
        self, slots: Sequence[int], observations: Sequence[dict], infos: Sequence[dict] | None = None
    ) -> list[int]:
        """One step of several episodes (their contexts ``slots``), batched."""
        return self.step([self._slots[i] for i in slots], observations)

    @torch.no_grad()
    def step(
        self,
        contexts: Sequence[DTState],
        observations: Sequence[dict],
        legal: Sequence[Tensor | np.ndarray | None] | None = None,
    ) -> list[int]:
        """Append each observation to its context and return the arg-max actions; contexts of equal length
        share one forward pass."""
        if not observations:
            return []
        k = self.model.config.context
        encoded = self.model.state_emb(obs_to_tensors(list(observations), self.device))  # (B, C), once each
        for i, ctx in enumerate(contexts):
            ctx.states = [*ctx.states, encoded[i : i + 1]][-k:]
        legal = legal or [None] * len(contexts)
        actions: list[int] = [0] * len(contexts)
        for length in sorted({len(ctx.states) for ctx in contexts}):
            group = [i for i, ctx in enumerate(contexts) if len(ctx.states) == length]
            logits = self._logits([contexts[i] for i in group], length)  # (G, A)
            for row, i in zip(logits, group, strict=True):
                mask = combine_masks(self.action_mask, legal[i], device=self.device)
                actions[i] = int((row if mask is None else row.masked_fill(~mask, float("-inf"))).argmax())
        for ctx, action in zip(contexts, actions, strict=True):
            ctx.actions = [*ctx.actions, action][-k:]
            ctx.t += 1
        return actions

    def _logits(self, contexts: Sequence[DTState], length: int) -> Tensor:
        past = [ctx.actions[-(length - 1) :] if length > 1 else [] for ctx in contexts]
        actions = torch.tensor([[*p, 0] for p in past], device=self.device)  # (G, L); last is a placeholder
        steps = torch.stack([torch.arange(c.t - length + 1, c.t + 1, device=self.device) for c in contexts])
        rtg = torch.full(actions.shape, self.target_return, device=self.device)
        states = torch.stack([torch.cat(c.states) for c in contexts])  # (G, L, C)
        return self.model.forward_embedded(states, rtg, actions, steps)[:, -1]


@dataclass
class DTState:
    """The rolling context of one episode: encoded states (each (1, C)), past actions, step counter."""

    states: list[Tensor] = field(default_factory=list)
    actions: list[int] = field(default_factory=list)
    t: int = 0


class DTLearner:
    """The ``dt`` learner: :meth:`fit` trains a :class:`DecisionTransformer` on K-step windows."""

    name = "dt"

    config_cls = DTConfig

    def fit(
        self,
        episodes: Sequence[EpisodeLike],
        config: DTConfig,
        progress: ProgressFn | None = None,
        task: object | None = None,
    ) -> DTContext:
        """Train on ``episodes`` (a held-out slice of them picks the epoch); return the rolling-context policy."""
        device = resolve_device(config.device)
        train_episodes, heldout_episodes = holdout_split(
            episodes, training_config(config).holdout, config.seed
        )
        allowed = allowed_actions(config, task)
        mask = None if allowed is None else torch.from_numpy(allowed).to(device)
        windows = build_windows(train_episodes, config.context, device)
        heldout = build_windows(heldout_episodes, config.context, device) if heldout_episodes else None
        num_roles = windows.obs["roles"].shape[-1] if "roles" in windows.obs else 0
        model = DecisionTransformer(config, num_roles=num_roles).to(device)
        outside = 0
        if mask is not None:
            outside = int((windows.mask & ~mask[windows.actions]).sum())
            windows = within(windows, mask)
            heldout = within(heldout, mask) if heldout is not None else None
        curve = train_dt(model, windows, heldout, action_mask=mask, progress=progress)
        policy = DTContext(model, action_mask=mask, curves=[curve.to_dict()])
        if mask is not None:
            policy.diagnostics["outside_action_set"] = outside
        return policy

    def save(self, policy: DTContext, path: str | Path, meta: Mapping[str, object] | None = None) -> None:
        """Write the policy's transformer, config and training curves atomically."""
        allowed = None if policy.action_mask is None else policy.action_mask.cpu().numpy()
        extra = {"curves": policy.diagnostics.get("curves", []), **mask_meta(allowed)}
        save_dt(path, policy.model, {**(meta or {}), **extra})

    def load(self, path: str | Path, device: str = "cpu") -> DTContext:
        """The policy saved by :meth:`save`."""
        meta = load_checkpoint(path).meta
        allowed = mask_from_meta(meta)
        mask = None if allowed is None else torch.from_numpy(allowed).to(device)
        return DTContext(load_dt(path, device), action_mask=mask, curves=meta.get("curves", []))


def save_dt(path: str | Path, model: DecisionTransformer, meta: Mapping[str, object] | None = None) -> None:
    """Write ``model`` (weights, config, action/role counts and ``meta``) atomically to ``path``."""
    save_model(path, model, meta)


def load_dt(path: str | Path, device: str = "cpu") -> DecisionTransformer:
    """Rebuild the :class:`DecisionTransformer` saved by :func:`save_dt`."""
    return load_model(path, DecisionTransformer, DTConfig, device)
