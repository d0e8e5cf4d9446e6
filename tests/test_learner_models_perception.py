"""ABIL perception on synthetic tensors: probabilities, fitting, padding invariance and malformed atoms."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from learner_model_data import random_obs, with_padding_row

from minibehavior_abil.learners.abil.perception import (
    PerceptionConfig,
    PerceptionNet,
    atom_targets,
    fit_perception,
)
from minibehavior_abil.learners.features import obs_to_tensors

pytestmark = pytest.mark.usefixtures("one_torch_thread")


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
    assert losses[-1] < 0.5 * losses[0]  # (training may stop early at converged_loss)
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
