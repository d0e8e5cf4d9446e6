"""ABIL-BC against BC on installing_a_printer at a realistic budget (minutes; ``pytest -m slow ... -s``).

Both train with their default configs on the same 200 Basic demonstrations (the suite's demonstration seeds of
learner seed 0) and are evaluated on the same 100 episodes (the suite's evaluation seeds) of Basic and Gen
(one distractor object never seen in training). Goal (issue 4): ABIL-BC >= 0.9 on Basic and >= 0.8 on Gen;
BC clearly lower on Gen.
"""

from __future__ import annotations

import time

import pytest
import torch

from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.evaluation import evaluate
from minibehavior_abil.learners import get_learner
from minibehavior_abil.learners.base import pop_grounding_accuracy
from minibehavior_abil.runner.configs import make_config
from minibehavior_abil.spec.suite import load_suite
from minibehavior_abil.spec.task import load_task

TASK = "installing_a_printer"
DEMOS = 200
EPISODES = 100
MARGIN = 0.2
"""How much lower than ABIL-BC "clearly lower" means for BC on Gen."""


@pytest.mark.slow
def test_abil_bc_generalises_where_bc_does_not() -> None:
    torch.set_num_threads(1)
    suite = load_suite("minibehavior")
    spec = load_task(TASK, "base")
    start = time.perf_counter()
    episodes = [expert_episode(spec, seed) for seed in suite.demo_seeds(0, DEMOS)]
    print(f"\n{DEMOS} demonstrations of {TASK}: {time.perf_counter() - start:.1f} s")
    success: dict[tuple[str, str], float] = {}
    for name in ("abil-bc", "bc"):
        learner = get_learner(name)
        config = make_config(learner.config_cls, {"device": "cpu"}, 0)
        start = time.perf_counter()
        policy = learner.fit(episodes, config, task=spec)
        train_seconds = time.perf_counter() - start
        for variant in ("base", "gen"):
            summary = evaluate(policy, TASK, variant, suite.eval_seeds(EPISODES))
            success[name, variant] = summary.success_rate
            grounding = pop_grounding_accuracy(policy)
            print(f"{name:8s} {variant:5s} success {summary.success_rate:.2f}  goal {summary.goal_fraction:.2f}  "
                  f"steps {summary.mean_steps:5.1f}  {summary.seconds_per_episode * 1e3:6.1f} ms/episode  "
                  f"grounding {grounding:.3f}  (trained in {train_seconds:.0f} s)")  # fmt: skip
    assert success["abil-bc", "base"] >= 0.9
    assert success["abil-bc", "gen"] >= 0.8
    assert success["bc", "gen"] <= success["abil-bc", "gen"] - MARGIN
