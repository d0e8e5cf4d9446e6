"""Torch-side learner models on synthetic tensors: shapes, masking invariances, seeding, checkpoints, overfit."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import torch

from minibehavior_abil.learners.abil.perception import (
    PerceptionConfig,
    PerceptionNet,
    atom_targets,
    fit_perception,
)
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
from minibehavior_abil.learners.dt import (
    DecisionTransformer,
    DTConfig,
    DTContext,
    DTLearner,
    build_windows,
    load_dt,
    save_dt,
    train_dt,
)
from minibehavior_abil.learners.features import obs_to_tensors
from minibehavior_abil.learners.modules import ObjectSetEncoder

NUM_CAT = 12
SMALL_BC = BCConfig(
    d_model=32, max_epochs=150, patience=150, holdout=0.0, batch_size=16, lr=3e-3, device="cpu"
)
SMALL_DT = DTConfig(
    d_model=32,
    context=4,
    max_epochs=150,
    patience=150,
    holdout=0.0,
    batch_size=8,
    lr=3e-3,
    dropout=0.0,
    device="cpu",
)


@pytest.fixture(autouse=True, scope="module")
def one_torch_thread():
    """Run like a benchmark worker: one torch thread (restored afterwards)."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


@dataclass(frozen=True)
class FakeEpisode:
    """The fields learners read from ``data.episode.Episode``."""

    observations: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray


def random_obs(rng: np.random.Generator, n: int, carrying: int = -1, roles: int = 0) -> dict[str, np.ndarray]:
    """One observation dict in the contract's format, with random contents."""
    objects = np.zeros((n, 15), dtype=np.int16)
    objects[:, 0] = rng.integers(0, NUM_CAT, n)
    objects[:, 1:3] = rng.integers(0, 8, (n, 2))
    objects[:, 3] = rng.integers(0, 3, n)
    objects[:, 4:6] = rng.integers(1, 3, (n, 2))
    objects[:, 7:] = rng.integers(0, 2, (n, 8))
    if carrying >= 0:
        objects[carrying, 1:4] = -1
        objects[carrying, 6] = 1
    obs = {
        "objects": objects,
        "mask": np.ones(n, dtype=np.int8),
        "agent": np.array([rng.integers(0, 8), rng.integers(0, 8), rng.integers(0, 4)], dtype=np.int16),
        "carrying": np.array([carrying], dtype=np.int16),
    }
    if roles:
        obs["roles"] = rng.integers(0, 2, (n, roles)).astype(np.float32)
    return obs


def random_episode(rng: np.random.Generator, n: int, t: int) -> FakeEpisode:
    steps = [random_obs(rng, n) for _ in range(t + 1)]
    observations = {k: np.stack([s[k] for s in steps]) for k in steps[0]}
    rewards = np.zeros(t, dtype=np.float32)
    rewards[-1] = 1.0
    return FakeEpisode(observations, rng.integers(0, 15, t), rewards)


def with_padding_row(obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The same observation plus one masked row of junk."""
    junk = np.full((1, 15), 3, dtype=np.int16)
    out = dict(obs)
    out["objects"] = np.concatenate([obs["objects"], junk])
    out["mask"] = np.concatenate([obs["mask"], np.zeros(1, dtype=np.int8)])
    return out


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
    assert np.mean(losses[-10:]) < 0.5 * np.mean(losses[:10])
    policy = BCLearner().fit(episodes, BCConfig(d_model=16, max_epochs=1, batch_size=4, device="cpu"))
    assert isinstance(policy, Policy)
    policy.reset()
    assert 0 <= policy.act(random_obs(rng, 9)) < 15  # trained on 3-4 rows, run on 9


def test_dt_overfits_two_episodes() -> None:
    rng = np.random.default_rng(7)
    episodes = [random_episode(rng, 3, 7), random_episode(rng, 2, 3)]
    windows = build_windows(episodes, context=4)
    assert windows.state_index.shape == (4 + 1, 4)  # 7 - 4 + 1 windows + 1 right-padded window
    assert windows.mask[-1].tolist() == [True, True, True, False]
    assert torch.all(windows.rtg[windows.mask] == 1.0)
    model = DecisionTransformer(SMALL_DT)
    losses = train_dt(model, windows).train_loss
    assert np.mean(losses[-10:]) < 0.5 * np.mean(losses[:10])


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


def perception_setup() -> tuple[PerceptionNet, dict, torch.Tensor]:
    # predicates: 0 handsfree (0-ary), 1 open (1-ary), 2 ontop (2-ary), 3 dusty (1-ary)
    net = PerceptionNet(
        PerceptionConfig(d_model=32, max_epochs=100, patience=100, batch_size=64, lr=3e-3, device="cpu"),
        [0, 1, 2, 1],
    )
    rng = np.random.default_rng(12)
    obs = obs_to_tensors([random_obs(rng, 4, carrying=c) for c in (-1, 0, -1, 2, -1, -1)])
    atoms = torch.tensor([[0, -1, -1], [1, 0, -1], [2, 0, 1], [2, 3, 2], [3, 1, -1], [1, 3, -1]])
    return net, obs, atoms


def test_perception_probabilities_and_fit() -> None:
    net, obs, atoms = perception_setup()
    probs = net(obs, atoms)
    assert probs.shape == (6, 6) and bool(((probs >= 0) & (probs <= 1)).all())
    # targets readable from the observation: handsfree, open bit of row 0, dusty bit of row 1
    targets = torch.stack(
        [
            (obs["carrying"][:, 0] < 0).float(),
            obs["objects"][:, 0, 10].float(),
            torch.zeros(6),
            torch.zeros(6),
            obs["objects"][:, 1, 7].float(),
            obs["objects"][:, 3, 10].float(),
        ],
        1,
    )
    weights = torch.tensor([1.0, 1.0, 0.0, 0.0, 1.0, 1.0])
    losses = fit_perception(net, atom_targets(net, obs, targets, weights), None, atoms).train_loss
    assert np.mean(losses[-10:]) < 0.5 * np.mean(losses[:10])
    # a masked padding row changes no probability
    padded = obs_to_tensors(
        [{k: v[i].numpy() for k, v in obs.items() if k != "valid"} for i in range(6)]
        + [with_padding_row({k: v[0].numpy() for k, v in obs.items() if k != "valid"})]
    )
    torch.testing.assert_close(net(padded, atoms)[:6], net(obs, atoms), atol=1e-5, rtol=1e-5)


@pytest.mark.parametrize(
    "bad",
    [[[0, 1, -1]], [[1, -1, -1]], [[2, 0, -1]], [[1, 4, -1]], [[5, -1, -1]]],
    ids=["nullary-with-arg", "unary-no-arg", "binary-one-arg", "row-out-of-range", "bad-predicate"],
)
def test_perception_rejects_malformed_atoms(bad: list[list[int]]) -> None:
    net, obs, _ = perception_setup()
    with pytest.raises(ValueError, match="atom|predicate"):
        net(obs, torch.tensor(bad))
