"""Decision Transformer (Chen et al. 2021, arXiv 2106.01345), nanoGPT-sized and written in this repo.

Each timestep contributes three tokens, (return-to-go, state, action), each plus a timestep embedding; a causal
GPT over the 3K tokens of a K-step context predicts a_t from the hidden state of the s_t token. States are
encoded by the shared :class:`~.modules.ObjectSetEncoder`; the blocks are :class:`~.modules.TransformerBlock`
(causal). Training data is in :mod:`.dt_data`, inference (rolling contexts) in :mod:`.dt_policy`. The token layout follows kzl's
``models/decision_transformer.py``; attention, MLP and Block follow nanoGPT's ``model.py``
(https://github.com/karpathy/nanoGPT/blob/master/model.py). Windows shorter than K are padded on the
*right*, so a causal mask alone keeps padding out of every real token's view and no attention mask is needed.
ABIL-DT reuses :class:`DecisionTransformer` as a per-operator head (``num_roles``, ``action_mask``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import torch
import torch.nn.functional as F
from torch import Tensor, nn

from .base import EpisodeLike, LearnerConfig, ProgressFn
from .checkpoints import load_checkpoint, load_model, save_model
from .dt_data import DTWindows, build_windows, featurized_windows
from .dt_policy import DTContext
from .fitting import TrainingCurve, fit_epochs, holdout_split
from .modules import (
    NUM_ACTIONS,
    ObjectSetEncoder,
    TransformerBlock,
    init_parameters,
    mask_logits,
    resolve_device,
)


@dataclass(frozen=True)
class DTConfig(LearnerConfig):
    """Hyperparameters of the Decision Transformer (the shared ones are :class:`~.base.LearnerConfig`'s)."""

    n_layer: int = 2
    """Transformer blocks."""
    context: int = 10
    """K, timesteps per context window (3K tokens)."""
    dropout: float = 0.1
    """Dropout on embeddings, attention and MLP outputs."""
    max_timestep: int = 256
    """Size of the timestep embedding table; later timesteps share the last entry."""
    encoder_layers: int = 0
    """Set-attention blocks in the state encoder (0: rows pooled without interacting; as for BC, faster at the
    same validation success, ``benchmarks/config_ablation.py``)."""
    target_return: float = 1.0
    """Return-to-go given at inference (1.0 = ask for success)."""
    lr: float = 1e-3
    """AdamW learning rate."""
    weight_decay: float = 1e-4
    """AdamW weight decay on weight matrices."""
    batch_size: int = 64
    """Context windows per minibatch."""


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
            config.num_categories, d, num_roles=num_roles, layers=config.encoder_layers, n_head=config.n_head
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
        train_episodes, heldout_episodes = holdout_split(episodes, config.holdout, config.seed)
        windows = build_windows(train_episodes, config.context, device)
        heldout = build_windows(heldout_episodes, config.context, device) if heldout_episodes else None
        num_roles = windows.obs["roles"].shape[-1] if "roles" in windows.obs else 0
        model = DecisionTransformer(config, num_roles=num_roles).to(device)
        curve = train_dt(model, windows, heldout, progress=progress)
        return DTContext(model, curves=[curve.to_dict()])

    def save(self, policy: DTContext, path: str | Path, meta: Mapping[str, object] | None = None) -> None:
        """Write the policy's transformer, config and training curves atomically."""
        save_dt(path, policy.model, {**(meta or {}), "curves": policy.diagnostics.get("curves", [])})

    def load(self, path: str | Path, device: str = "cpu") -> DTContext:
        """The policy saved by :meth:`save`."""
        return DTContext(load_dt(path, device), curves=load_checkpoint(path).meta.get("curves", []))


def save_dt(path: str | Path, model: DecisionTransformer, meta: Mapping[str, object] | None = None) -> None:
    """Write ``model`` (weights, config, action/role counts and ``meta``) atomically to ``path``."""
    save_model(path, model, meta)


def load_dt(path: str | Path, device: str = "cpu") -> DecisionTransformer:
    """Rebuild the :class:`DecisionTransformer` saved by :func:`save_dt`."""
    return load_model(path, DecisionTransformer, DTConfig, device)
