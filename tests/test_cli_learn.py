"""``abil-bench train`` and ``eval`` through typer's test runner: tiny trainings, a few evaluation episodes."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_invoke import invoke

TASK = "installing_a_printer"
# Small budgets: the commands' behaviour is under test here, not the learners' accuracy.
QUICK = {
    "bc": ["max_epochs=2", "min_epoch_steps=5"],
    "abil-bc": ["max_epochs=2", "perception_max_epochs=2", "rounds=1", "max_rounds=1", "restarts=0"],
}


@pytest.fixture(scope="module")
def checkpoints(tmp_path_factory) -> dict[str, Path]:
    """A bc and an abil-bc checkpoint trained by the command on 4 demonstrations."""
    root = tmp_path_factory.mktemp("learn")
    paths = {}
    for method, overrides in QUICK.items():
        out = root / f"{method}.pt"
        sets = [arg for field in overrides for arg in ("--set", field)]
        result = invoke("train", method, TASK, "--demos", 4, *sets, "--out", out, "--cache", root / "cache")
        assert result.exit_code == 0, result.output
        assert f"trained {method} on 4 demonstrations of {TASK}/base" in result.output
        assert "kept epoch" in result.output  # the curve summary of each network
        paths[method] = out
    return paths


@pytest.mark.parametrize("method", sorted(QUICK))
def test_eval_prints_the_summary_of_a_trained_checkpoint(checkpoints, method) -> None:
    result = invoke("eval", checkpoints[method], TASK, "--episodes", 3)
    assert result.exit_code == 0, result.output
    assert f"{method} on {TASK}/base" in result.output and "success" in result.output


def test_eval_with_true_atoms_keeps_the_policies_and_stops_scoring_perception(checkpoints) -> None:
    normal = invoke("eval", checkpoints["abil-bc"], TASK, "--episodes", 3)
    assert "grounding accuracy per predicate" in normal.output  # perception was scored
    result = invoke("eval", checkpoints["abil-bc"], TASK, "--episodes", 3, "--true-atoms")
    assert result.exit_code == 0, result.output
    assert "true atoms" in result.output
    # The filter read the truth, not perception, so perception was not scored.
    assert "grounding accuracy per predicate" not in result.output


def test_true_atoms_on_a_policy_without_a_state_filter_is_one_line_and_exit_2(checkpoints) -> None:
    result = invoke("eval", checkpoints["bc"], TASK, "--true-atoms")
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and "--true-atoms" in lines[0] and "bc checkpoint" in lines[0]


def test_eval_of_a_missing_checkpoint_is_one_line_and_exit_2(tmp_path) -> None:
    result = invoke("eval", tmp_path / "nope.pt", TASK)
    assert result.exit_code == 2 and "no such checkpoint" in result.output


def test_train_refuses_an_unknown_method_and_a_bad_field(tmp_path) -> None:
    for args, message in (
        (["train", "nope", TASK], "nope"),
        (["train", "bc", TASK, "--set", "no_such_field=1"], "no_such_field"),
    ):
        result = invoke(*args, "--cache", tmp_path)
        assert result.exit_code == 2 and message in result.output, result.output


def test_eval_takes_a_checkpoint_of_a_suite_run(checkpoints, tmp_path) -> None:
    """A suite run names the method under the job that trained it, not at the top of the metadata."""
    from minibehavior_abil.learners import get_learner

    learner = get_learner("bc")
    run_checkpoint = tmp_path / "0123abcd.pt"
    learner.save(learner.load(checkpoints["bc"]), run_checkpoint, {"job": {"method": "bc", "task": TASK}})
    result = invoke("eval", run_checkpoint, TASK, "--episodes", 2)
    assert result.exit_code == 0, result.output
    assert f"bc on {TASK}/base" in result.output


def one_error_line(result) -> str:
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    return lines[0]


def test_train_into_an_unwritable_out_is_one_line_before_any_work(tmp_path) -> None:
    """A folder under a regular file cannot be made, even as root; nothing is trained, no demonstration made."""
    blocker = tmp_path / "file.txt"
    blocker.write_text("not a folder")
    cache = tmp_path / "cache"
    result = invoke("train", "bc", TASK, "--demos", 2, "--out", blocker / "sub" / "bc.pt", "--cache", cache)
    line = one_error_line(result)
    assert line == f"error: --out: cannot write to {blocker / 'sub'}: Not a directory"
    assert not cache.exists() and blocker.read_text() == "not a folder"
    folder = one_error_line(invoke("train", "bc", TASK, "--out", tmp_path, "--cache", cache))
    assert f"--out: {tmp_path} is a folder; give the checkpoint's file name" in folder
    assert not cache.exists()


def _not_checkpoints(folder: Path) -> dict[str, Path]:
    """Files ``eval`` may be handed by mistake: each made here, none a checkpoint of a known learner."""
    import torch

    from minibehavior_abil.learners.checkpoints import save_checkpoint

    files = {
        "empty": b"",
        "text": b"hello\n",
        "json": b'{"a": 1}\n',
        "binary": bytes(range(256)) * 4,
    }
    paths = {}
    for name, data in files.items():
        paths[name] = folder / f"{name}.pt"
        paths[name].write_bytes(data)
    paths["tensor"] = folder / "tensor.pt"
    torch.save(torch.zeros(2), paths["tensor"])
    paths["other class"] = folder / "other.pt"  # format 1, says bc, holds no BC network
    save_checkpoint(paths["other class"], {}, {}, {"method": "bc", "seed": 0, "demos": 4})
    paths["no method"] = folder / "nomethod.pt"
    save_checkpoint(paths["no method"], {}, {}, {"seed": 0})
    return paths


def test_eval_of_a_file_that_is_not_a_checkpoint_is_one_line_and_exit_2(tmp_path) -> None:
    for name, path in _not_checkpoints(tmp_path).items():
        line = one_error_line(invoke("eval", path, TASK, "--episodes", 1))
        assert line.startswith(f"error: {path}: not a checkpoint written by abil-bench train or run ("), name
