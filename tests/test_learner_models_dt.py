"""The decision transformer on synthetic tensors: it overfits, is causal, and its rolling context matches a full
forward pass.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
from learner_model_data import SMALL_DT, random_episode, random_obs

from minibehavior_abil.learners.base import Policy
from minibehavior_abil.learners.dt import (
    DecisionTransformer,
    DTConfig,
    DTContext,
    DTLearner,
    build_windows,
    train_dt,
)
from minibehavior_abil.learners.features import obs_to_tensors

pytestmark = pytest.mark.usefixtures("one_torch_thread")


def test_dt_overfits_two_episodes() -> None:
    rng = np.random.default_rng(7)
    episodes = [random_episode(rng, 3, 7), random_episode(rng, 2, 3)]
    windows = build_windows(episodes, context=4)
    assert windows.state_index.shape == (4 + 1, 4)  # 7 - 4 + 1 windows + 1 right-padded window
    assert windows.mask[-1].tolist() == [True, True, True, False]
    assert torch.all(windows.rtg[windows.mask] == 1.0)
    model = DecisionTransformer(SMALL_DT)
    losses = train_dt(model, windows).train_loss
    assert losses[-1] < 0.5 * losses[0]  # (training may stop early at converged_loss)


def test_dt_is_causal() -> None:
    """Later tokens (states, actions, padding) never change earlier predictions, nor a_t its own."""
    rng = np.random.default_rng(13)
    dt = DecisionTransformer(SMALL_DT).eval()
    seq = {k: v[None] for k, v in obs_to_tensors([random_obs(rng, 3) for _ in range(4)]).items()}
    actions, steps, rtg = torch.tensor([[1, 2, 3, 4]]), torch.arange(4)[None], torch.ones(1, 4)
    base = dt(seq, rtg, actions, steps)
    later = {k: v.clone() for k, v in seq.items()}
    later["objects"][0, 2:] = torch.from_numpy(random_obs(rng, 3)["objects"]).long()
    changed = dt(later, rtg, torch.tensor([[1, 2, 9, 9]]), steps)
    torch.testing.assert_close(base[:, :2], changed[:, :2])
    assert not torch.allclose(base[:, 2:], changed[:, 2:])


def test_dt_context_rolls_and_resets() -> None:
    rng = np.random.default_rng(8)
    policy = DTLearner().fit(
        [random_episode(rng, 3, 5)], DTConfig(d_model=16, context=3, max_epochs=1, device="cpu")
    )
    assert isinstance(policy, DTContext) and isinstance(policy, Policy)
    legal = np.zeros(15, dtype=bool)
    legal[[0, 1, 2]] = True
    for _ in range(6):  # longer than the context
        assert policy.act(random_obs(rng, 3), legal_action_mask=legal) in (0, 1, 2)
    assert len(policy._states) == 3
    policy.reset()
    assert policy._states == [] and policy._t == 0


def test_dt_context_cached_states_match_full_forward() -> None:
    """Inference encodes each state once; the logits equal a full forward pass over the window."""
    rng = np.random.default_rng(11)
    policy = DTLearner().fit(
        [random_episode(rng, 3, 6)], DTConfig(d_model=16, context=4, max_epochs=1, device="cpu")
    )
    observations = [random_obs(rng, 3) for _ in range(6)]
    chosen = [policy.act(obs) for obs in observations]
    window = observations[-4:]
    states = {k: v[None] for k, v in obs_to_tensors(window).items()}
    actions = torch.tensor([[*chosen[-4:-1], 0]])
    steps = torch.arange(2, 6)[None]
    rtg = torch.full(actions.shape, policy.target_return)
    with torch.no_grad():
        logits = policy.model(states, rtg, actions, steps)[0, -1]
    assert int(logits.argmax()) == chosen[-1]


def test_a_batch_of_short_windows_is_cut_to_its_longest_and_keeps_every_real_logit() -> None:
    """Batches drop the padding steps after every window's last real one; the real steps' logits are the
    ones of the full-length windows (right padding, causal attention)."""
    rng = np.random.default_rng(5)
    windows = build_windows([random_episode(rng, 3, 2), random_episode(rng, 2, 3)], context=6)
    model = DecisionTransformer(dataclasses.replace(SMALL_DT, context=6)).eval()
    obs, rtg, actions, steps, mask = windows.batch(torch.arange(2))
    assert mask.shape == (2, 3) and mask.sum().item() == 5
    full = windows.obs, windows.rtg, windows.actions, windows.timesteps  # the uncut (2, 6) windows
    whole = model({k: v[windows.state_index] for k, v in full[0].items()}, full[1], full[2], full[3])
    cut = model(obs, rtg, actions, steps)
    torch.testing.assert_close(cut[mask], whole[windows.mask])


def test_every_keeps_the_first_window_of_every_episode_and_one_per_stride_within_it() -> None:
    """The held-out windows (``every(K)``): one per K steps of each episode. Before, every K-th window of the
    whole table was kept, so of ten episodes shorter than K (one window each, like ABIL's operator segments)
    only one early-stopped the head."""
    rng = np.random.default_rng(2)
    short = [random_episode(rng, 2, t) for t in (3, 4, 2, 5, 3, 4, 2, 3, 4, 5)]
    windows = build_windows([*short, random_episode(rng, 2, 25)], context=10)
    held = windows.every(10)
    assert len(windows) == 10 + 16 and len(held) == 10 + 2
    assert held.start.tolist() == [0] * 11 + [10]
    assert torch.equal(held.state_index[-1, 0], windows.state_index[-6, 0])  # the long episode's step 10
