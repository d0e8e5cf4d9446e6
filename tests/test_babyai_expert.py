"""The BabyAI suite's expert (minigrid's BabyAIBot): it solves every level, and its demonstrations are stored
as Minari datasets like Mini-BEHAVIOR's."""

from __future__ import annotations

import numpy as np
import pytest

from minibehavior_abil.babyai.env import FROM_MINIGRID
from minibehavior_abil.babyai.expert import babyai_expert_episode
from minibehavior_abil.babyai.task import BabyTaskSpec, all_babyai_specs, load_babyai_task
from minibehavior_abil.data.demos import dataset_namespace, get_or_create_demos, load_demos

SPECS = all_babyai_specs()
IDS = [s.gym_id for s in SPECS]


def _check_bot(baby: BabyTaskSpec, seeds: int) -> None:
    lengths = []
    for seed in range(seeds):
        episode = babyai_expert_episode(baby, seed)  # raises ExpertError on a failure
        assert episode.success and episode.terminations[-1] and not episode.truncations.any()
        assert set(episode.actions.tolist()) <= set(FROM_MINIGRID.values())
        lengths.append(len(episode))
    assert max(lengths) <= baby.max_steps
    assert 2 <= np.mean(lengths) <= 15  # the reference measured 3-13 steps on these levels


@pytest.mark.parametrize("baby", SPECS, ids=IDS)
def test_bot_solves_20_seeds_within_the_cap(baby: BabyTaskSpec) -> None:
    _check_bot(baby, 20)


@pytest.mark.slow
@pytest.mark.parametrize("baby", SPECS, ids=IDS)
def test_bot_solves_200_seeds_within_the_cap(baby: BabyTaskSpec) -> None:
    _check_bot(baby, 200)


def test_demonstrations_round_trip_through_minari(tmp_path) -> None:
    spec = load_babyai_task("unlock")
    episodes = get_or_create_demos(
        "unlock",
        "base",
        5,
        0,
        spec.version,
        root=tmp_path,
        generate=lambda seed: babyai_expert_episode(spec, seed),
        metadata={"gym_id": spec.gym_id, "algorithm_name": "BabyAIBot"},
        namespace=dataset_namespace(spec.gym_id),
    )
    loaded = load_demos("abilbabyai/unlock-base-n5-s0-v0", root=tmp_path)
    assert loaded == episodes
    assert loaded[0].observations["objects"].shape[1:] == (spec.num_rows + 2, 15)
    assert loaded[0].privileged["subgoal"][0] == "GoNextToSubgoal"
