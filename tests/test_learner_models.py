"""Torch-side learner models on synthetic tensors: the object-set encoder's shapes and masking invariances, BC
(seeding, overfitting), action masks, roles and checkpoints.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch
from learner_model_data import NUM_CAT, SMALL_BC, SMALL_DT, random_episode, random_obs, with_padding_row

from minibehavior_abil.learners.base import Policy
from minibehavior_abil.learners.bc import (
    BCConfig,
    BCLearner,
    BCNet,
    BCPolicy,
    load_bc,
    save_bc,
    train_bc,
    transition_set,
    transitions,
)
from minibehavior_abil.learners.checkpoints import load_checkpoint, save_checkpoint
from minibehavior_abil.learners.dt import DecisionTransformer, DTConfig, DTContext, load_dt, save_dt
from minibehavior_abil.learners.features import obs_to_tensors
from minibehavior_abil.learners.modules import ObjectSetEncoder

pytestmark = pytest.mark.usefixtures("one_torch_thread")


def test_obs_to_tensors_pads_to_the_largest_n() -> None:
    rng = np.random.default_rng(0)
    t = obs_to_tensors([random_obs(rng, 2), random_obs(rng, 4, roles=2)])
    assert t["objects"].shape == (2, 4, 15) and t["objects"].dtype == torch.long
    assert t["mask"].tolist() == [[True, True, False, False], [True] * 4]
    assert t["valid"].tolist() == t["mask"].tolist()
    assert t["roles"].shape == (2, 4, 2) and t["roles"][0].abs().sum() == 0


def test_forward_shapes() -> None:
    rng = np.random.default_rng(1)
    obs = obs_to_tensors([random_obs(rng, 3), random_obs(rng, 5, carrying=1)])
    assert ObjectSetEncoder(NUM_CAT, 16)(obs).shape == (2, 16)
    assert BCNet(SMALL_BC)(obs).shape == (2, 15)
    dt = DecisionTransformer(SMALL_DT).eval()
    seq = {k: v[None].expand(3, *v.shape) for k, v in obs.items()}  # (B=3, K=2, ...)
    zeros = torch.zeros(3, 2, dtype=torch.long)
    assert dt(seq, torch.ones(3, 2), zeros, zeros).shape == (3, 2, 15)


def test_empty_and_fully_masked_observations_are_finite() -> None:
    rng = np.random.default_rng(2)
    obs = random_obs(rng, 3)
    obs["mask"][:] = 0
    out = BCNet(SMALL_BC).eval()(obs_to_tensors(obs))
    assert torch.isfinite(out).all()


def test_masked_padding_row_does_not_change_outputs() -> None:
    rng = np.random.default_rng(3)
    obs = random_obs(rng, 4, carrying=2)
    bc = BCNet(SMALL_BC).eval()
    a, b = bc(obs_to_tensors(obs)), bc(obs_to_tensors(with_padding_row(obs)))
    torch.testing.assert_close(a, b, atol=1e-5, rtol=1e-5)
    # batch padding (another, larger observation in the batch) changes nothing either
    c = bc(obs_to_tensors([obs, random_obs(rng, 7)]))[:1]
    torch.testing.assert_close(a, c, atol=1e-5, rtol=1e-5)
    dt = DecisionTransformer(SMALL_DT).eval()
    one = torch.ones(1, 1)
    zero = torch.zeros(1, 1, dtype=torch.long)
    seq_a = {k: v[None] for k, v in obs_to_tensors(obs).items()}
    seq_b = {k: v[None] for k, v in obs_to_tensors(with_padding_row(obs)).items()}
    torch.testing.assert_close(dt(seq_a, one, zero, zero), dt(seq_b, one, zero, zero), atol=1e-5, rtol=1e-5)


def test_bc_is_invariant_to_row_permutation() -> None:
    rng = np.random.default_rng(4)
    obs = random_obs(rng, 6, carrying=1)
    perm = rng.permutation(6)
    permuted = dict(obs, objects=obs["objects"][perm], mask=obs["mask"][perm])
    permuted["carrying"] = np.array([int(np.flatnonzero(perm == 1)[0])], dtype=np.int16)
    bc = BCNet(SMALL_BC).eval()
    torch.testing.assert_close(bc(obs_to_tensors(obs)), bc(obs_to_tensors(permuted)), atol=1e-5, rtol=1e-5)


def test_same_seed_gives_identical_weights_and_training() -> None:
    a, b, c = BCNet(SMALL_BC), BCNet(SMALL_BC), BCNet(BCConfig(d_model=32, seed=1))
    for (_, pa), (_, pb) in zip(a.state_dict().items(), b.state_dict().items(), strict=True):
        assert torch.equal(pa, pb)
    assert not torch.equal(a.head[0].weight, c.head[0].weight)
    rng = np.random.default_rng(5)
    obs, actions = transitions([random_episode(rng, 3, 6)])
    cfg = BCConfig(d_model=32, max_epochs=2, batch_size=4, device="cpu")
    nets = [BCNet(cfg), BCNet(cfg)]
    losses = [train_bc(net, transition_set(net, obs, actions)).train_loss for net in nets]
    assert losses[0] == losses[1]
    assert all(torch.equal(x, y) for x, y in zip(*(n.state_dict().values() for n in nets), strict=True))


def test_bc_overfits_two_episodes_and_policy_acts() -> None:
    rng = np.random.default_rng(6)
    episodes = [random_episode(rng, 3, 8), random_episode(rng, 4, 8)]
    obs, actions = transitions(episodes)
    assert obs["objects"].shape == (16, 4, 15)
    net = BCNet(SMALL_BC)
    losses = train_bc(net, transition_set(net, obs, actions)).train_loss
    assert losses[-1] < 0.5 * losses[0]  # (training may stop early at converged_loss)
    policy = BCLearner().fit(episodes, BCConfig(d_model=16, max_epochs=1, batch_size=4, device="cpu"))
    assert isinstance(policy, Policy)
    policy.reset()
    assert 0 <= policy.act(random_obs(rng, 9)) < 15  # trained on 3-4 rows, run on 9


def test_action_subset_mask() -> None:
    rng = np.random.default_rng(9)
    subset = torch.zeros(15, dtype=torch.bool)
    subset[[2, 9, 12]] = True
    obs = obs_to_tensors([random_obs(rng, 3) for _ in range(5)])
    logits = BCNet(SMALL_BC)(obs, subset)
    assert torch.isneginf(logits[:, ~subset]).all() and torch.isfinite(logits[:, subset]).all()
    policy = BCPolicy(BCNet(SMALL_BC), action_mask=subset)
    assert all(subset[policy.act(random_obs(rng, 3))] for _ in range(10))
    dt = DTContext(DecisionTransformer(SMALL_DT), action_mask=subset)
    assert all(subset[dt.act(random_obs(rng, 3))] for _ in range(6))
    with pytest.raises(ValueError, match="outside action_mask"):
        net = BCNet(SMALL_BC)
        train_bc(net, transition_set(net, obs, torch.full((5,), 3)), action_mask=subset)


def test_roles_change_the_output() -> None:
    rng = np.random.default_rng(10)
    obs = random_obs(rng, 4, roles=2)
    net = BCNet(SMALL_BC, num_roles=2).eval()
    flipped = dict(obs, roles=1.0 - obs["roles"])
    assert not torch.allclose(net(obs_to_tensors(obs)), net(obs_to_tensors(flipped)))


def test_checkpoint_round_trip(tmp_path) -> None:
    rng = np.random.default_rng(11)
    obs = obs_to_tensors([random_obs(rng, 3), random_obs(rng, 2)])
    bc = BCNet(SMALL_BC, num_roles=1).eval()
    save_bc(tmp_path / "bc" / "model.pt", bc, meta={"task": "installing_a_printer"})
    loaded = load_bc(tmp_path / "bc" / "model.pt")
    assert loaded.config == bc.config and loaded.num_roles == 1
    torch.testing.assert_close(loaded(obs), bc(obs))
    dt = DecisionTransformer(SMALL_DT).eval()
    save_dt(tmp_path / "dt.pt", dt)
    seq = {k: v[None] for k, v in obs.items()}
    zero = torch.zeros(1, 2, dtype=torch.long)
    torch.testing.assert_close(
        load_dt(tmp_path / "dt.pt")(seq, torch.ones(1, 2), zero, zero), dt(seq, torch.ones(1, 2), zero, zero)
    )
    ckpt = load_checkpoint(tmp_path / "dt.pt")
    assert DTConfig(**ckpt.config) == SMALL_DT and ckpt.meta["class"] == "DecisionTransformer"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bc", "dt.pt"]  # no temporary files left
    with pytest.raises(ValueError, match="not a minibehavior_abil checkpoint"):
        torch.save({"x": 1}, tmp_path / "bad.pt")
        load_checkpoint(tmp_path / "bad.pt")
    save_checkpoint(tmp_path / "plain.pt", {}, {"a": 1}, {})
    assert load_checkpoint(tmp_path / "plain.pt").config == {"a": 1}
