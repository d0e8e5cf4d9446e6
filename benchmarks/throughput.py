"""Training throughput (section (d) of ``learner_speed.py``): samples per CPU second, new loop against a reference.

The reference is the training loop of the code before issue 8, kept here: minibatches of 64 drawn uniformly
with replacement, ``torch.optim.AdamW`` with its defaults (the per-parameter for-loop on CPU), gradient clipping
at 1.0, the encoder's features (row geometry, agent features) built from the raw observation tensors inside
every forward pass, and the encoder's set-attention block as it was (one block, its MLP 4x wide with GELU;
today's encoders have no block by default). The new loop is :func:`minibehavior_abil.learners.fitting.fit_epochs` with the learners'
default configs: features precomputed once per dataset, ``foreach`` AdamW, epochs of shuffled minibatches of
the default batch size. Both train the same network on the same samples, for BC, one ABIL operator head (BC
head, its argument roles and action mask) and ABIL perception.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from torch import Tensor, nn

from minibehavior_abil.learners.abil.agent import AbilBCConfig
from minibehavior_abil.learners.abil.operators import HEADS, segments
from minibehavior_abil.learners.abil.perception import (
    atom_targets,
    fit_perception,
    make_perception,
    perception_loss,
    stack_states,
)
from minibehavior_abil.learners.abil.symbolic import SymbolicModel, build_symbolic_model
from minibehavior_abil.learners.abil.training import abduction_rounds
from minibehavior_abil.learners.bc import BCConfig, BCNet, train_bc, transition_set, transitions
from minibehavior_abil.learners.features import index_obs, obs_to_tensors
from minibehavior_abil.learners.modules import ObjectSetEncoder, mlp
from minibehavior_abil.spec.knowledge.kb import load_knowledge

REFERENCE_BATCH = 64
REFERENCE_LAYERS = 1
"""Set-attention blocks of the reference BC and operator-head encoders (one before issue 8; none today)."""
Problem = tuple[
    nn.Module, dict[str, Tensor], Callable[[nn.Module, dict[str, Tensor], Tensor], Tensor], Callable
]
"""(fresh network, raw observation tensors, loss(net, obs, index), new-loop trainer(net, epochs) -> samples)."""


def as_before(net: nn.Module) -> nn.Module:
    """``net`` with the object encoders' attention-block MLPs as before issue 8 (4 x d_model, GELU)."""
    for module in net.modules():
        if isinstance(module, ObjectSetEncoder):
            for block in module.blocks:
                width = block.proj.in_features
                block.mlp = mlp([width, 4 * width, width], activation=nn.GELU)
    return net


def reference_samples_per_second(
    net: nn.Module, obs: dict[str, Tensor], loss_at: Callable, seconds: float
) -> float:
    """Samples per CPU second of the reference loop, run for at least ``seconds``."""
    net = as_before(net)
    optimizer = torch.optim.AdamW(net.parameters(), lr=1e-3)
    gen = torch.Generator().manual_seed(0)
    size = len(obs["objects"])
    steps, start = 0, time.process_time()
    net.train()
    while time.process_time() - start < seconds or steps < 5:
        index = torch.randint(size, (REFERENCE_BATCH,), generator=gen)
        loss = loss_at(net, index_obs(obs, index), index)  # features built inside the forward pass
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(net.parameters(), 1.0)
        optimizer.step()
        steps += 1
    return steps * REFERENCE_BATCH / (time.process_time() - start)


def new_samples_per_second(train: Callable[[int], int], size: int, seconds: float) -> float:
    """Samples per CPU second of ``fit_epochs`` (the featurization of the dataset included), whole epochs."""
    epochs = max(1, round(seconds * 20_000 / max(size, 1)))  # about ``seconds`` at 20k samples/s
    start = time.process_time()
    samples = train(epochs)
    return samples / (time.process_time() - start)


def bc_problem(episodes: Sequence) -> Problem:
    """Plain BC on every transition."""
    obs, actions = transitions(episodes)

    def loss_at(net: nn.Module, batch: dict[str, Tensor], index: Tensor) -> Tensor:
        return F.cross_entropy(net(batch), actions[index])

    def train(epochs: int) -> int:
        config = BCConfig(max_epochs=epochs, patience=epochs, device="cpu")
        net = BCNet(config)
        return train_bc(net, transition_set(net, obs, actions)).samples

    return BCNet(BCConfig(device="cpu", layers=REFERENCE_LAYERS)), obs, loss_at, train


def oracle_paths(episodes: Sequence, task: Any) -> tuple[SymbolicModel, list]:
    """The symbolic model of ``task`` and every episode's abduced (states, fired) path, abduced from the true
    atoms (the ``abil-oracle`` row's abduction): the labels and segments ABIL trains on once perception is right,
    without the minutes of perception rounds."""
    model = build_symbolic_model(load_knowledge(task.key), task)
    config = AbilBCConfig(oracle=True, device="cpu")
    return model, abduction_rounds(episodes, [], model, config, torch.device("cpu")).paths


def busiest_operator(episodes: Sequence, model: SymbolicModel, paths: Sequence) -> tuple[str, list, Tensor]:
    """The operator with the most abduced steps: its name, its segments and its head's action mask (the
    schema's actions and every demonstrated one, as ``train_operator_policies`` builds it)."""
    by_operator: dict[str, list] = {}
    for part in segments(episodes, paths, model):
        by_operator.setdefault(part.operator, []).append(part)
    name, chosen = max(by_operator.items(), key=lambda item: sum(len(p.actions) for p in item[1]))
    mask = model.operator_actions[name].copy()
    for part in chosen:
        mask[np.asarray(part.actions)] = True
    return name, chosen, torch.as_tensor(mask)


def perception_data(
    episodes: Sequence, model: SymbolicModel, paths: Sequence
) -> tuple[dict[str, Tensor], Tensor, Tensor]:
    """Perception's samples of one abduction round: every state's raw observation tensors, its abduced truth
    of every atom (M, A) and the atoms' (predicate, arg0, arg1) index triples (A, 3)."""
    targets = torch.as_tensor(
        np.concatenate([model.truth[states] for states, _ in paths]), dtype=torch.float32
    )
    return obs_to_tensors(stack_states(episodes)), targets, torch.as_tensor(model.atom_index)


def operator_problem(episodes: Sequence, task: Any) -> Problem:
    """The ABIL-BC head of the operator with the most abduced steps (true atoms abduce the segments)."""
    model, paths = oracle_paths(episodes, task)
    _, chosen, mask = busiest_operator(episodes, model, paths)
    config = AbilBCConfig(oracle=True, device="cpu")
    obs, actions = transitions(chosen)

    def loss_at(net: nn.Module, batch: dict[str, Tensor], index: Tensor) -> Tensor:
        return F.cross_entropy(net(batch, mask), actions[index])

    def train(epochs: int) -> int:
        net = HEADS["bc"].build(dataclasses.replace(config, max_epochs=epochs, patience=epochs))
        return train_bc(net, transition_set(net, obs, actions), None, mask).samples

    return HEADS["bc"].build(dataclasses.replace(config, layers=REFERENCE_LAYERS)), obs, loss_at, train


def perception_problem(episodes: Sequence, task: Any) -> Problem:
    """Perception fitted to the abduced truth of every state (what one abduction round trains)."""
    model, paths = oracle_paths(episodes, task)
    obs, targets, atoms = perception_data(episodes, model, paths)
    config = AbilBCConfig(oracle=True, device="cpu")

    def loss_at(net: nn.Module, batch: dict[str, Tensor], index: Tensor) -> Tensor:
        return perception_loss(net, batch, atoms, targets[index])

    def train(epochs: int) -> int:
        net = make_perception(
            dataclasses.replace(config, perception_max_epochs=epochs, patience=epochs), "cpu"
        )
        return fit_perception(net, atom_targets(net, obs, targets), None, atoms).samples

    return make_perception(config, torch.device("cpu")), obs, loss_at, train


def throughput_rows(episodes: Sequence, task: Any, seconds: float) -> list[tuple[str, int, float, float]]:
    """(what, samples in the dataset, reference samples/s, new samples/s) for BC, an operator head, perception."""
    problems = {
        "bc": bc_problem(episodes),
        "abil operator head (bc)": operator_problem(episodes, task),
        "abil perception": perception_problem(episodes, task),
    }
    rows = []
    for label, (net, obs, loss_at, train) in problems.items():
        reference = reference_samples_per_second(net, obs, loss_at, seconds)
        new = new_samples_per_second(train, len(obs["objects"]), seconds)
        rows.append((label, len(obs["objects"]), reference, new))
        print(
            f"  {label}: reference {reference:,.0f} samples/s, new {new:,.0f} ({new / reference:.1f}x)",
            flush=True,
        )
    return rows
