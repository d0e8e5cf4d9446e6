"""Decision Transformer inference: a rolling K-step context per episode, episodes batched in lockstep."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import Tensor, nn

from .features import obs_to_tensors
from .modules import combine_masks


class DTContext:
    """Greedy inference for one episode with a rolling K-step context (a :class:`~.base.Policy`).

    The return-to-go stays at ``target_return``: rewards are 0 until the episode succeeds and ends.

    Args:
        model: a trained :class:`~.dt.DecisionTransformer` (not imported here: it imports this module).
        target_return: the RTG to condition on (default ``model.config.target_return``).
        action_mask: optional bool (A,) subset always applied (ABIL operator heads).
        curves: the training curves (``diagnostics["curves"]``).
    """

    def __init__(
        self,
        model: nn.Module,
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
