"""Config ablation: training CPU seconds and validation success of learner configs side by side, in one run.

Trains every ``--methods`` x ``--tasks`` pair once per ``--configs`` entry (comma-separated ``FIELD=VALUE``
overrides; ``-`` is the default config; a field a method's config lacks is left out for that method) on the same expert demonstrations, and evaluates each on
*validation* seeds: the demonstration seeds of learner seed ``--validation-seed`` (99 by default), which no
preset trains on and which lie apart from every evaluation seed, so that a choice made from this table is not
tuned on the leaderboard's episodes. Prints CPU seconds of training (one torch thread), the ratio of each
config's seconds to the first config's, and the success on every ``--variants`` entry (Basic and Gen by
default; ``--train-variant n1 --variants base n3`` for a compositional split).

    python benchmarks/config_ablation.py --methods bc abil-dt --tasks making_tea sorting_books \\
        --configs - layers=0 --demos 100 --episodes 50
    python benchmarks/config_ablation.py --suite babyai --methods abil-dt --tasks pickup_open \\
        --variants pickup open unlock --configs - layers=1 --demos 200
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time

import torch

from minibehavior_abil import evaluate, get_learner, load_suite, make_config
from minibehavior_abil.domains import suite_domain
from minibehavior_abil.learners import UnknownLearnerError
from minibehavior_abil.learners.base import ContractError
from minibehavior_abil.runner.configs import parse_value
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.seed_ranges import SeedOverlap, check_seed_ranges, seed_ranges
from minibehavior_abil.spec.suite import Suite


class ArgumentError(ValueError):
    """A bad suite, task, method or config override on the command line (printed as one line)."""


def parse_config(text: str) -> dict:
    """``-`` -> {}; ``a=1,b=x`` -> {"a": 1, "b": "x"} (values parsed as ``--set`` values are)."""
    if text == "-":
        return {}
    items = [i.partition("=") for i in text.split(",")]
    malformed = [field + sep + value for field, sep, value in items if not (field and sep and value)]
    if malformed:
        raise ArgumentError(
            f"--configs {text!r}: expected FIELD=VALUE[,FIELD=VALUE...] or -, got {malformed[0]!r}"
        )
    return {field: parse_value(value) for field, _, value in items}


def for_config(config_cls: type, text: str) -> dict:
    """The overrides of ``text`` that ``config_cls`` has a field for (``layers=0,encoder_layers=0`` sets the
    encoder depth of BC/ABIL and of the DT alike)."""
    names = {f.name for f in dataclasses.fields(config_cls)}
    return {k: v for k, v in parse_config(text).items() if k in names}


def success(policy, suite, key: str, variant: str, seeds: range) -> float:
    """Success rate of ``policy`` on the suite's ``(key, variant)`` over ``seeds``, in the suite's env; NaN
    (printed as ``nan``) when the task has no such variant (BabyAI's gotosingle has no Gen)."""
    try:
        spec = suite_domain(suite).tasks.load_task(key, variant)
    except SpecError:
        return math.nan
    return evaluate(policy, spec, variant, seeds, make_env=suite_domain(suite).make_env).success_rate


def checked_arguments(args: argparse.Namespace) -> Suite:
    """The suite, after checking every task, method and config override before anything is trained (a mistake
    in the last config must not surface after an hour of training); raises :class:`ArgumentError`."""
    try:
        suite = load_suite(args.suite)
        for key in args.tasks:
            suite_domain(suite).tasks.load_task(key, args.train_variant)
        learners = [get_learner(method) for method in args.methods]
    except (SpecError, UnknownLearnerError, ContractError) as exc:
        raise ArgumentError(str(exc)) from None
    _check_seeds(suite, args)
    for method, learner in zip(args.methods, learners, strict=True):
        for text in args.configs:
            overrides = for_config(learner.config_cls, text)  # a malformed text raises ArgumentError
            try:
                make_config(learner.config_cls, overrides, args.seed)
            except ValueError as exc:
                raise ArgumentError(f"--configs {text!r} for {method}: {exc}") from None
    return suite


def _check_seeds(suite: Suite, args: argparse.Namespace) -> None:
    """The training demonstrations (``--seed``), the validation episodes (``--validation-seed``) and every
    preset's evaluation seeds are three disjoint ranges; else :class:`ArgumentError` naming both ranges."""
    evaluation = max(preset.eval_episodes for preset in suite.presets.values())
    validation = [(args.validation_seed, args.episodes)]
    try:
        check_seed_ranges(seed_ranges(suite, [args.seed], [args.demos], [evaluation], validation))
    except SeedOverlap as exc:
        raise ArgumentError(f"--seed {args.seed}, --validation-seed {args.validation_seed}: {exc}") from None


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--suite", default="minibehavior", help="minibehavior or babyai")
    parser.add_argument("--methods", nargs="+", default=["bc", "dt", "abil-bc", "abil-dt"])
    parser.add_argument("--tasks", nargs="+", default=["making_tea", "sorting_books"])
    parser.add_argument("--configs", nargs="+", default=["-", "layers=0"], help="override sets; - = default")
    parser.add_argument("--demos", type=int, default=100)
    parser.add_argument("--episodes", type=int, default=50, help="validation episodes per variant")
    parser.add_argument("--seed", type=int, default=0, help="learner seed (picks the demonstrations)")
    parser.add_argument(
        "--validation-seed", type=int, default=99, help="learner seed whose demo seeds validate"
    )
    parser.add_argument("--train-variant", default="base", help="variant the demonstrations come from")
    parser.add_argument("--variants", nargs="+", default=["base", "gen"], help="variants validated on")
    args = parser.parse_args()
    torch.set_num_threads(1)
    suite = checked_arguments(args)
    expert_episode = suite_domain(suite).expert_episode
    validation = suite.demo_seeds(args.validation_seed, args.episodes)
    print(
        f"{'task':34s} {'method':8s} {'config':28s} {'train s':>8s} {'ratio':>6s} "
        + " ".join(f"{v:>6s}" for v in args.variants),
        flush=True,
    )
    for key in args.tasks:
        spec = suite_domain(suite).tasks.load_task(key, args.train_variant)
        episodes = [expert_episode(spec, seed) for seed in suite.demo_seeds(args.seed, args.demos)]
        for method in args.methods:
            learner, first = get_learner(method), None
            for text in args.configs:
                config = make_config(learner.config_cls, for_config(learner.config_cls, text), args.seed)
                start = time.process_time()
                policy = learner.fit(episodes, config, task=spec)
                seconds = time.process_time() - start
                first = seconds if first is None else first
                rates = [success(policy, suite, key, v, validation) for v in args.variants]
                print(
                    f"{key:34s} {method:8s} {text:28s} {seconds:8.1f} {seconds / first:6.2f} "
                    + " ".join(f"{r:6.2f}" for r in rates),
                    flush=True,
                )


if __name__ == "__main__":
    try:
        main()
    except ArgumentError as exc:  # checked before training: a bad suite, task, method or override, one line
        raise SystemExit(f"config_ablation: {exc}") from None
