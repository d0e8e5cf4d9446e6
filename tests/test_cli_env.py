"""``abil-bench list | validate | render | play`` through typer's test runner."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import imageio.v3 as iio
import pytest
import typer
from typer.testing import CliRunner

from minibehavior_abil.cli import tasks as cli_tasks
from minibehavior_abil.cli import view as cli_view
from minibehavior_abil.data import demos
from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.checks import validate_paths
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.resources import tasks_dir
from minibehavior_abil.spec.checks import kind_of

RUNNER = CliRunner()


@pytest.fixture(scope="module")
def app() -> typer.Typer:
    app = typer.Typer()
    cli_tasks.register(app)
    cli_view.register(app)
    return app


def _run(app: typer.Typer, *args: str):
    result = RUNNER.invoke(app, [str(a) for a in args])
    assert "Traceback" not in result.output, result.output
    return result


def test_list(app):
    result = _run(app, "list")
    assert result.exit_code == 0
    for text in ("sorting_books", "MiniBehavior/SortingBooks-Gen-v1", "10x10", "max_steps"):
        assert text in result.output


def test_list_json(app):
    result = _run(app, "list", "--json")
    assert result.exit_code == 0
    rows = json.loads(result.output)
    assert {row["gym_id"] for row in rows} == {k for k in gym.registry if k.startswith("MiniBehavior/")}
    row = next(r for r in rows if r["gym_id"] == "MiniBehavior/SortingBooks-v1")
    assert (row["width"], row["height"], row["objects"]["book"]) == (10, 10, 2)


def test_validate_the_repository(app):
    result = _run(app, "validate")
    assert result.exit_code == 0, result.output
    assert "0 errors" in result.output


def _task_text(key: str, init: str = "(onfloor printer_0)", objects: str = "{table: 1, printer: 1}") -> str:
    return (
        f"key: {key}\nversion: 0\ndescription: test\nroom: {{size: 8}}\nmax_steps: 30\n"
        f"objects: {objects}\ninit:\n  - {init}\ngoal: (ontop printer_0 table_0)\n"
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("key: [unclosed\n", "invalid YAML"),
        (_task_text("wrong_key"), "must equal the file name"),
        (_task_text("broken", objects="{table: 1, printer: 1, spaceship: 1}"), "spaceship"),
        (_task_text("broken", init="(inside printer_0 table_0)"), "table cannot contain anything"),
    ],
)
def test_validate_reports_broken_files(app, tmp_path, text, expected):
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    result = _run(app, "validate", path)
    assert result.exit_code == 2, result.output
    assert "broken.yaml" in result.output and expected in result.output
    assert "1 files checked" in result.output


def test_validate_missing_file_and_folders(app, tmp_path):
    result = _run(app, "validate", tmp_path / "nope.yaml")
    assert result.exit_code == 2 and "nope.yaml" in result.output
    (tmp_path / "ok.yaml").write_text(_task_text("ok"))
    assert validate_paths([tmp_path]) == []
    assert kind_of(tasks_dir() / "_objects.yaml") == "catalog"
    assert kind_of(tasks_dir() / "suites" / "minibehavior.yaml") == "suite"
    assert kind_of(Path("knowledge/making_tea.yaml")) == "knowledge"


def test_render_png(app, tmp_path):
    out = tmp_path / "frame.png"
    result = _run(app, "render", "sorting_books", "--seed", "3", "--out", out, "--tile-size", "16")
    assert result.exit_code == 0, result.output
    assert iio.imread(out).shape == (160, 160, 3)


def test_render_gif(app, tmp_path):
    out = tmp_path / "episode.gif"
    result = _run(
        app, "render", "MiniBehavior/MakingTea-Gen-v1", "--actions", "left,forward,2,open", "--out", out
    )
    assert result.exit_code == 0, result.output
    frames = iio.imread(out, index=None)
    assert frames.ndim == 4 and frames.shape[1:3] == (384, 384) and len(frames) >= 2
    assert iio.immeta(out).get("loop") == 0
    result = _run(app, "render", "SortingBooks", "--random", "5", "--out", tmp_path / "random.gif")
    assert result.exit_code == 0 and "6 frame(s)" in result.output


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["render", "no_such_task", "--out", "x.png"], "sorting_books"),
        (["render", "sorting_books", "--variant", "n9", "--out", "x.png"], "base, gen"),
        (["render", "sorting_books", "--actions", "jump", "--out", "x.gif"], "pickup_0"),
        (["render", "sorting_books", "--out", "x.jpg"], ".png or .gif"),
        (["play", "no_such_task"], "sorting_books"),
    ],
)
def test_bad_arguments_list_the_choices(app, tmp_path, args, expected):
    result = _run(app, *[str(tmp_path / a) if a.startswith("x.") else a for a in args])
    assert result.exit_code == 2
    assert expected in result.output


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--random", "-5"], "--random: expected a number >= 0, got -5"),
        (["--seed", "-1"], "--seed: expected a number >= 0, got -1"),
        (["--tile-size", "0"], "--tile-size: expected a number >= 1, got 0"),
        (["--fps", "0", "--random", "2"], "--fps: expected frames per second > 0, got 0.0"),
    ],
)
def test_render_numbers_out_of_range_are_one_line_before_any_drawing(app, tmp_path, args, expected):
    out = tmp_path / "frames.gif"
    result = _run(app, "render", "sorting_books", *args, "--out", out)
    assert result.exit_code == 2, result.output
    assert result.output.strip().splitlines() == [f"error: {expected}"]
    assert not out.exists()


def test_render_replays_a_demo(app, tmp_path):
    from random_actor import random_actor

    from minibehavior_abil.data.rollout import record_episode

    env = gym.make("MiniBehavior/InstallingAPrinter-v0")
    episodes = demos.get_or_create_demos(
        "installing_a_printer",
        "base",
        2,
        7,
        0,
        tmp_path,
        lambda seed: record_episode(env, random_actor(seed), seed),
    )
    directory = demos.dataset_dir(demos.dataset_id("installing_a_printer", "base", 2, 7, 0), tmp_path)
    out = tmp_path / "replay.gif"
    result = _run(app, "render", "--demo", directory, "--index", "1", "--out", out)
    assert result.exit_code == 0, result.output
    assert f"{len(episodes[1].actions) + 1} frame(s)" in result.output and "seed 8" in result.output


def test_render_demo_of_a_missing_dataset(app, tmp_path):
    result = _run(app, "render", "--demo", tmp_path / "missing", "--out", tmp_path / "x.gif")
    assert result.exit_code == 2 and "missing" in result.output


def test_play_without_a_display(app, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    result = _run(app, "play", "sorting_books")
    assert result.exit_code == 1
    assert "no display" in result.output


class ScriptedWindow:
    """Stands in for :class:`HumanWindow`: replays keys and records what was shown."""

    def __init__(self, keys: list[str]) -> None:
        self.keys, self.shown = list(keys), []

    def show(self, frame, caption: str = "") -> None:
        self.shown.append((frame.shape, caption))

    def wait_key(self) -> str:
        return self.keys.pop(0) if self.keys else "escape"


def test_play_loop_maps_the_keys(capsys):
    env = HouseholdEnv("sorting_books")
    window = ScriptedWindow(["up", "left", "0", "q", "r", "escape", "up"])
    cli_view.play_loop(env, window, seed=0)
    out = capsys.readouterr().out
    assert "step 1: forward" in out and "step 2: left" in out and "step 3: pickup_0" in out
    assert "goal_fraction=" in out and "'q' does nothing" in out and "reset" in out
    assert len(window.shown) == 5 and window.keys == ["up"]  # reset, 3 steps, reset; Esc stopped it
    assert set(cli_view.KEYS.values()) == set(Action.__members__)  # every action has a key
