"""FLOP rate of training (section (e) of ``learner_speed.py``): each network's GFLOP/s against the matmul ceiling.

The ceiling is a plain ``MATMUL_SIZE`` x ``MATMUL_SIZE`` matrix product in fp32 and in bf16, measured in the same
run (median of several rounds), because on a shared machine only a ratio against a baseline taken alongside
means anything. Each network (BC, DT, ABIL perception with ABIL-BC's and with ABIL-DT's config, the ABIL-BC
and ABIL-DT operator heads) trains through its learner's own training function (``train_bc``, ``train_dt``,
``fit_perception``, ``HEADS[...].train``) on one epoch of exactly ``steps`` minibatches of its default batch
size: once inside :class:`torch.utils.flop_counter.FlopCounterMode`, which counts the matrix products and
attention of the forward and the backward pass (about 3x the forward's; the optimiser's elementwise updates
count as none), then timed without it. The same seed draws the same minibatches, so both runs do the same
work. What a fit does once before its first step (build the network, featurize its samples) is counted and
timed alone and subtracted: a real fit spreads it over thousands of steps, this short one would not. Achieved
GFLOP/s = the steps' FLOPs / their CPU seconds (median of ``repeats`` fits), and each fit's ratio is against
fp32 matmuls timed just before and after it (the median ratio is reported).
"""

from __future__ import annotations

import dataclasses
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import torch
from throughput import busiest_operator, oracle_paths, perception_data
from torch.utils.flop_counter import FlopCounterMode, sdpa_backward_flop_count, sdpa_flop_count

from minibehavior_abil.learners.abil.agent import AbilBCConfig, AbilConfig, AbilDTConfig
from minibehavior_abil.learners.abil.operators import HEADS
from minibehavior_abil.learners.abil.perception import (
    PerceptionVocabulary,
    atom_targets,
    fit_perception,
    make_perception,
)
from minibehavior_abil.learners.base import LearnerConfig
from minibehavior_abil.learners.bc import BCConfig, BCNet, train_bc, transition_set, transitions
from minibehavior_abil.learners.dt import (
    DecisionTransformer,
    DTConfig,
    build_windows,
    featurized_windows,
    train_dt,
)
from minibehavior_abil.learners.fitting import TrainingCurve

MATMUL_SIZE = 1024
"""Side of the square matrices of the ceiling (large enough for the BLAS kernel's peak on one core)."""


@dataclass(frozen=True)
class Network:
    """One network to measure: a label, its minibatch size, a fit of a fresh copy of it and that fit's setup."""

    label: str
    batch_size: int
    fit: Callable[[], TrainingCurve]
    """Builds the network (same seed every call) and trains it for the fixed number of steps."""
    setup: Callable[[], object]
    """What ``fit`` does before its first step (build the network, featurize the samples), done alone."""


@dataclass(frozen=True)
class Rate:
    """What one network's measurement found."""

    label: str
    batch_size: int
    steps: int
    samples: int
    flops: int
    """Forward and backward FLOPs of the steps, as ``FlopCounterMode`` counts them."""
    seconds: float
    """CPU seconds of the steps: the fit's median less its setup's."""
    ceiling: float
    """fp32 matmul GFLOP/s measured around the timed fits (median)."""
    ratio: float
    """Achieved / fp32 matmul: the median over the timed fits of each fit's rate against the matmuls measured
    just before and after it."""

    @property
    def gflops(self) -> float:
        """Achieved GFLOP/s."""
        return self.flops / self.seconds / 1e9


def matmul_gflops(dtype: torch.dtype, repeats: int, rounds: int, size: int = MATMUL_SIZE) -> float:
    """GFLOP/s of ``size`` x ``size`` @ ``size`` x ``size`` products in ``dtype`` (2 size^3 FLOPs each): the
    median over ``rounds`` of ``repeats`` products timed together."""
    gen = torch.Generator().manual_seed(0)
    a, b = (torch.randn(size, size, generator=gen).to(dtype) for _ in range(2))
    out = torch.mm(a, b)  # the first product picks the kernel and allocates: not timed
    rates = []
    for _ in range(rounds):
        start = time.process_time()
        for _ in range(repeats):
            torch.mm(a, b, out=out)
        rates.append(2 * size**3 * repeats / (time.process_time() - start) / 1e9)
    return statistics.median(rates)


def _attention_flops(
    query: Any, key: Any, value: Any, *args: Any, out_shape: Any = None, **kwargs: Any
) -> int:
    return sdpa_flop_count(query, key, value)


def _attention_backward_flops(
    grad_out: Any, query: Any, key: Any, value: Any, *args: Any, out_shape: Any = None, **kwargs: Any
) -> int:
    return sdpa_backward_flop_count(grad_out, query, key, value)


def counted_flops(run: Callable[[], object]) -> int:
    """FLOPs of ``run()`` as ``FlopCounterMode`` counts them (forward and, if ``run`` trains, backward).

    Why the extra formulas: on CPU, attention without dropout (the encoders' pooling, the DT at inference)
    runs ``_scaled_dot_product_flash_attention_for_cpu``, which torch's table does not list, so it would count
    as 0; it does the same products as the kernels the table lists, so it gets their formulas.
    """
    aten = torch.ops.aten
    cpu_attention = {
        aten._scaled_dot_product_flash_attention_for_cpu: _attention_flops,
        aten._scaled_dot_product_flash_attention_for_cpu_backward: _attention_backward_flops,
    }
    with FlopCounterMode(display=False, custom_mapping=cpu_attention) as counter:
        run()
    return counter.get_total_flops()


def fixed_steps(config: LearnerConfig, steps: int) -> Any:
    """``config`` with a budget of one epoch of exactly ``steps`` minibatches (for perception too), on CPU."""
    budget: dict[str, Any] = {
        "max_epochs": 1,
        "patience": 1,
        "min_epoch_steps": steps,
        "max_epoch_steps": steps,
        "device": "cpu",
    }
    if isinstance(config, AbilConfig):
        budget["perception_max_epochs"] = 1
    return dataclasses.replace(config, **budget)


def networks(episodes: Sequence, task: Any, steps: int) -> list[Network]:
    """Every network the learners train, on ``episodes`` of ``task``, each with a ``steps``-step budget.

    ABIL's perception and heads train on the segments abduced from the true atoms (what they train on once
    perception is right); the heads are those of the operator with the most abduced steps.
    """
    model, paths = oracle_paths(episodes, task)
    operator, parts, mask = busiest_operator(episodes, model, paths)
    obs, targets, atoms = perception_data(episodes, model, paths)
    vocabulary = PerceptionVocabulary.of(model)
    bc_obs, bc_actions = transitions(episodes)
    bc, dt = fixed_steps(BCConfig(), steps), fixed_steps(DTConfig(), steps)
    windows = build_windows(episodes, dt.context)
    abil_bc, abil_dt = fixed_steps(AbilBCConfig(), steps), fixed_steps(AbilDTConfig(), steps)

    def bc_fit() -> TrainingCurve:
        net = BCNet(bc)
        return train_bc(net, transition_set(net, bc_obs, bc_actions))

    def bc_setup() -> object:
        return transition_set(BCNet(bc), bc_obs, bc_actions)

    def dt_fit() -> TrainingCurve:
        return train_dt(DecisionTransformer(dt), windows)

    def dt_setup() -> object:
        return featurized_windows(windows, DecisionTransformer(dt).state_emb)

    return [
        Network("bc", bc.batch_size, bc_fit, bc_setup),
        Network("dt", dt.batch_size, dt_fit, dt_setup),
        *(_perception(config, vocabulary, obs, targets, atoms) for config in (abil_bc, abil_dt)),
        *(_head(config, operator, parts, mask) for config in (abil_bc, abil_dt)),
    ]


def _perception(
    config: AbilConfig, vocabulary: PerceptionVocabulary, obs: dict, targets: Any, atoms: Any
) -> Network:
    """ABIL's perception with ``config`` (its batch size and learning rate), fitted to the abduced truth."""

    def fit() -> TrainingCurve:
        net = make_perception(config, "cpu", vocabulary)
        return fit_perception(net, atom_targets(net, obs, targets), None, atoms)

    def setup() -> object:
        return atom_targets(make_perception(config, "cpu", vocabulary), obs, targets)

    return Network(f"abil perception (abil-{config.head})", config.batch_size, fit, setup)


def _head(config: AbilConfig, operator: str, parts: Sequence, mask: Any) -> Network:
    """The ABIL operator head of ``config.head`` for ``operator``, trained by ``HEADS[...].train``."""
    kind = HEADS[config.head]

    def fit() -> TrainingCurve:
        return kind.train(kind.build(config), parts, [], mask, None, f"operator {operator}", (0.0, 1.0))

    def setup() -> object:
        # What operators._train_bc_head / _train_dt_head (and train_dt) do before the first step.
        if config.head == "bc":
            return transition_set(kind.build(config), *transitions(parts))
        return featurized_windows(build_windows(parts, config.context), kind.build(config).state_emb)

    return Network(f"abil-{config.head} head ({operator})", config.batch_size, fit, setup)


def measure(network: Network, repeats: int, ceiling: Callable[[], float]) -> Rate:
    """Count the FLOPs of one fit and of its setup, then time ``repeats`` of each (the counted runs were the
    warm-up); the steps' share of both is the difference.

    Each timed fit sits between two measurements of ``ceiling()`` (fp32 matmul GFLOP/s), and its ratio is
    against their mean: the load of a shared machine moves within a run, so a ratio means something only
    against a baseline taken alongside.
    """
    flops = counted_flops(network.fit) - counted_flops(network.setup)
    setup = statistics.median(_seconds(network.setup)[0] for _ in range(max(1, repeats)))
    fits, ceilings, ratios = [], [], []
    before, curve = ceiling(), None
    for _ in range(max(1, repeats)):
        seconds, curve = _seconds(network.fit)
        after = ceiling()
        fits.append(seconds - setup)
        ceilings += [before, after]
        ratios.append(flops / fits[-1] / 1e9 / ((before + after) / 2))
        before = after
    if not isinstance(curve, TrainingCurve):
        raise TypeError(f"{network.label}: fit returned {type(curve).__name__}, not a TrainingCurve")
    return Rate(
        network.label,
        network.batch_size,
        curve.steps,
        curve.samples,
        flops,
        statistics.median(fits),
        statistics.median(ceilings),
        statistics.median(ratios),
    )


def _seconds(run: Callable[[], object]) -> tuple[float, object]:
    """CPU seconds of one call of ``run``, and its result."""
    start = time.process_time()
    result = run()
    return time.process_time() - start, result
