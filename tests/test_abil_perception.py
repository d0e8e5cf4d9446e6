"""ABIL's perception is argument-local (design D8'): an atom's probability depends on its argument rows only.

Checked on the real reset observation of every registered task and variant, with the knowledge base's own
atoms: removing any object row, or adding objects (copies of existing ones, or a masked padding row), leaves
the probabilities of every atom over the remaining objects unchanged. This is what lets a model trained with
one package ground three.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.learners.abil.perception import PerceptionConfig, PerceptionNet
from minibehavior_abil.learners.abil.symbolic import PREDICATES, build_symbolic_model
from minibehavior_abil.learners.features import obs_to_tensors
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.task import TaskSpec
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY


@pytest.fixture(scope="module")
def net() -> PerceptionNet:
    """An untrained net with large random weights: invariance is a property of the architecture, not of training."""
    model = PerceptionNet(PerceptionConfig(d_model=32, seed=3), [PREDICATE_ARITY[p] for p in PREDICATES])
    gen = torch.Generator().manual_seed(7)
    with torch.no_grad():
        for param in model.parameters():
            param.copy_(torch.randn(param.shape, generator=gen) * 0.5)
    return model.eval()


def _select_rows(obs: dict, rows: list[int]) -> dict:
    """The observation with only object ``rows`` (in that order); ``carrying`` re-indexed (-1 if dropped)."""
    out = dict(obs)
    out["objects"], out["mask"] = obs["objects"][rows], obs["mask"][rows]
    carried = int(obs["carrying"][0])
    out["carrying"] = np.array([rows.index(carried) if carried in rows else -1], dtype=np.int16)
    return out


def _probabilities(net: PerceptionNet, obs: dict, atoms: np.ndarray) -> np.ndarray:
    with torch.no_grad():
        return net.logits(obs_to_tensors(obs), torch.as_tensor(atoms)).numpy()[0]


def _reindexed(atoms: np.ndarray, rows: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """The atoms whose arguments all survive in ``rows``, re-indexed to the new row order; and their indices."""
    new = {old: i for i, old in enumerate(rows)}
    keep = [a for a, (_, r0, r1) in enumerate(atoms) if all(r < 0 or r in new for r in (r0, r1))]
    out = atoms[keep].copy()
    for column in (1, 2):
        out[:, column] = [new.get(int(r), -1) for r in out[:, column]]
    return out, np.array(keep, dtype=np.int64)


def _observation(spec: TaskSpec) -> tuple[dict, np.ndarray]:
    env = HouseholdEnv(spec.key, spec.variant)
    obs, _ = env.reset(seed=5)
    model = build_symbolic_model(load_knowledge(spec.key), spec)
    return obs, model.atom_index


def test_atoms_ignore_removed_objects(net: PerceptionNet, spec: TaskSpec) -> None:
    obs, atoms = _observation(spec)
    full = _probabilities(net, obs, atoms)
    n = len(obs["objects"])
    carried = int(obs["carrying"][0])
    for dropped in (r for r in range(n) if r != carried):  # the agent keeps what it carries
        rows = [r for r in range(n) if r != dropped]
        sub_atoms, keep = _reindexed(atoms, rows)
        if len(keep):
            got = _probabilities(net, _select_rows(obs, rows), sub_atoms)
            np.testing.assert_allclose(got, full[keep], atol=1e-5, err_msg=f"dropping row {dropped}")


def test_atoms_ignore_added_objects(net: PerceptionNet, spec: TaskSpec) -> None:
    obs, atoms = _observation(spec)
    n = len(obs["objects"])
    rows = list(range(n)) + list(range(n))  # every object twice: as many new objects as there were
    bigger = _select_rows(obs, rows)
    bigger["carrying"] = obs["carrying"].copy()  # the first copy stays the carried one
    hidden = dict(bigger, mask=np.concatenate([obs["mask"], np.zeros(n, dtype=obs["mask"].dtype)]))
    full = _probabilities(net, obs, atoms)
    np.testing.assert_allclose(_probabilities(net, bigger, atoms), full, atol=1e-5)
    np.testing.assert_allclose(_probabilities(net, hidden, atoms), full, atol=1e-5)


def test_an_objects_own_state_does_change_its_atoms(net: PerceptionNet) -> None:
    """The converse, so the checks above cannot pass by perception ignoring its inputs."""
    env = HouseholdEnv("opening_packages", "n3")
    obs, _ = env.reset(seed=0)
    model = build_symbolic_model(load_knowledge("opening_packages"), env.task)
    before = _probabilities(net, obs, model.atom_index)
    changed = dict(obs, objects=obs["objects"].copy())
    row = int(model.atom_index[model.atom_index[:, 1] >= 0, 1][0])
    changed["objects"][row, 1:3] += 1  # move the object one cell diagonally
    after = _probabilities(net, changed, model.atom_index)
    involved = (model.atom_index[:, 1] == row) | (model.atom_index[:, 2] == row)
    assert not np.allclose(after[involved], before[involved])
    np.testing.assert_allclose(after[~involved], before[~involved], atol=1e-5)
