"""Decision Transformer training data: K-step windows over a flat table of (featurized) states."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import torch
from torch import Tensor

from .base import EpisodeLike
from .features import index_obs, obs_to_tensors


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
        length = max(1, int(mask.sum(1).max())) if len(index) else self.mask.shape[1]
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


def featurized_windows(windows: DTWindows, encoder: torch.nn.Module) -> DTWindows:
    """``windows`` with its state table replaced by ``encoder.featurize`` of it (computed once for training)."""
    return replace(windows, obs=encoder.featurize(windows.obs))
