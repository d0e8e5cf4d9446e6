"""``abil-bench render | play``: draw and play the household tasks.

Neither command imports torch.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer

from minibehavior_abil.cli.common import TaskName, TileSize, VariantOption, fail, resolve_task

#: Keyboard of ``play`` (as in Mini-BEHAVIOR's manual_control.py), pygame key name -> action name.
KEYS: dict[str, str] = {
    "left": "left",
    "right": "right",
    "up": "forward",
    "0": "pickup_0",
    "1": "pickup_1",
    "2": "pickup_2",
    "3": "drop_0",
    "4": "drop_1",
    "5": "drop_2",
    "i": "drop_in",
    "t": "toggle",
    "o": "open",
    "c": "close",
    "k": "cook",
    "s": "slice",
}


def parse_actions(text: str) -> list[int]:
    """``"forward,left,pickup_0"`` (names or indices, comma or space separated) -> action indices."""
    from minibehavior_abil.env.actions import Action

    out = []
    for token in text.replace(",", " ").split():
        if token.isdigit() and int(token) < len(Action):
            out.append(int(token))
        elif token in Action.__members__:
            out.append(int(Action[token]))
        else:
            fail(f"unknown action {token!r} (valid choices: {', '.join(Action.__members__)})")
    return out


# ------------------------------------------------------------------------------------------------ render
def _demo_episode(path: str, index: int) -> tuple[str, str, int, list[int]]:
    from minibehavior_abil.data import demos

    try:
        task, variant, seed, actions = demos.load_episode_actions(path, index)
    except Exception as exc:  # any unreadable or foreign file: one line, no traceback
        fail(f"cannot read episode {index} of {path}: {type(exc).__name__}: {exc}")
    return task, variant, int(seed), [int(a) for a in actions]


RenderTask = Annotated[
    str | None, typer.Argument(help="Task key (sorting_books), gym name or gym id; omit with --demo.")
]
FrameFile = Annotated[
    Path, typer.Option("--out", "-o", help="Output file: .png (one frame) or .gif (the sequence).")
]
ActionsOption = Annotated[str | None, typer.Option(help='Actions to play, e.g. "forward,left,pickup_0".')]
RandomActions = Annotated[int | None, typer.Option("--random", help="Play N uniformly random actions.")]
DemoOption = Annotated[
    str | None,
    typer.Option(help="Replay an episode of a demonstration dataset (its directory or dataset id)."),
]
LegendFlag = Annotated[
    bool, typer.Option("--legend", help="Add a strip naming the agent and every category with its look.")
]


def render_command(
    task: RenderTask = None,
    *,
    out: FrameFile,
    variant: VariantOption = None,
    seed: Annotated[int, typer.Option(help="Layout seed of reset().")] = 0,
    actions: ActionsOption = None,
    random: RandomActions = None,
    demo: DemoOption = None,
    index: Annotated[int, typer.Option(help="Episode index in the --demo file.")] = 0,
    tile_size: TileSize = 32,
    fps: Annotated[float, typer.Option(help="GIF frames per second.")] = 4.0,
    highlight: Annotated[bool, typer.Option(help="Lighten the agent's 7x7 view.")] = False,
    legend: LegendFlag = False,
) -> None:
    """Draw a task: a PNG of the reset frame, or a GIF of an action sequence.

    A PNG shows the frame after the last action (the reset frame when no actions are given). The sequence stops
    early when the episode ends.

    Examples: `abil-bench render sorting_books --seed 3 --out books.png` (add `--legend` to name what is drawn),
    `abil-bench render making_tea --variant gen --actions "left,forward,open" --out tea.gif`,
    `abil-bench render cleaning_shoes --random 40 --out shoes.gif`,
    `abil-bench render --demo <dataset dir or id> --index 2 --out replay.gif` (task, variant, seed and actions
    come from the demonstration; needs minibehavior_abil.data.demos).
    """
    if out.suffix.lower() not in (".png", ".gif"):
        fail(f"--out must end in .png or .gif, got {out.name!r}")
    _check_render_numbers(seed, random, tile_size, fps)
    task, variant, seed, steps = _requested_episode(task, variant, seed, actions, demo, index)
    env, info = _reset(task, variant, seed)
    if random is not None:
        steps += _random_actions(env, seed, random)
    frames, info = _record(env, steps, _drawer(env, tile_size, highlight, legend), info)
    _write_frames(out, frames, fps)
    typer.echo(
        f"wrote {out} ({len(frames)} frame(s) of {env.task.gym_id}, seed {seed}; "
        f"success={info['success']}, goal_fraction={info['goal_fraction']:.2f})"
    )


def _check_render_numbers(seed: int, random: int | None, tile_size: int, fps: float) -> None:
    """Each number within its range, else one line naming the option and exit 2: numpy, gymnasium and imageio
    would raise deep inside (a negative ``--random`` count or seed, an empty image, a division by zero)."""
    for option, value, lowest in (
        ("--seed", seed, 0),
        ("--random", random, 0),
        ("--tile-size", tile_size, 1),
    ):
        if value is not None and value < lowest:
            fail(f"{option}: expected a number >= {lowest}, got {value}")
    if not fps > 0:
        fail(f"--fps: expected frames per second > 0, got {fps}")


def _requested_episode(
    task: str | None, variant: str | None, seed: int, actions: str | None, demo: str | None, index: int
) -> tuple[str, str | None, int, list[int]]:
    """``(task, variant, seed, actions)``: those of the ``--demo`` episode, else the ones given."""
    if demo is not None:
        task, variant, seed, steps = _demo_episode(demo, index)
    else:
        steps = parse_actions(actions) if actions else []
    if task is None:
        fail("give a TASK (or --demo); `abil-bench list` shows the tasks")
    return task, variant, seed, steps


def _reset(task: str, variant: str | None, seed: int) -> tuple[Any, dict]:
    """The task's environment reset with ``seed``, and the reset's info; a layout that cannot be sampled exits 2."""
    from minibehavior_abil.env.household import HouseholdEnv
    from minibehavior_abil.env.sampler import SamplingError

    key, variant = resolve_task(task, variant)
    env = HouseholdEnv(key, variant)
    try:
        _, info = env.reset(seed=seed)
    except SamplingError as exc:
        fail(str(exc))
    return env, info


def _random_actions(env: Any, seed: int, count: int) -> list[int]:
    """``count`` uniformly random actions, drawn from ``seed``."""
    import numpy as np

    return [int(a) for a in np.random.default_rng(seed).integers(env.action_space.n, size=count)]


def _drawer(env: Any, tile_size: int, highlight: bool, legend: bool) -> Callable[[], Any]:
    """A function drawing the environment's current frame (with the legend strip when asked)."""
    from minibehavior_abil.env.render import render_frame, with_legend

    def draw() -> Any:
        frame = render_frame(env.world, tile_size, highlight)
        return with_legend(frame, env.world, max(16, tile_size * 3 // 4)) if legend else frame

    return draw


def _record(env: Any, steps: list[int], draw: Callable[[], Any], info: dict) -> tuple[list, dict]:
    """The frame after reset and after each action until the episode ends, and the last step's info."""
    frames = [draw()]
    for action in steps:
        _, _, terminated, truncated, info = env.step(action)
        frames.append(draw())
        if terminated or truncated:
            break
    return frames, info


def _write_frames(out: Path, frames: list, fps: float) -> None:
    """The last frame as a PNG, or every frame as a looping GIF."""
    import imageio.v3 as iio
    import numpy as np

    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        if out.suffix.lower() == ".png":
            iio.imwrite(out, frames[-1])
        else:
            iio.imwrite(out, np.stack(frames), duration=1000.0 / fps, loop=0)
    except OSError as exc:
        fail(f"cannot write {out}: {exc}")


# ------------------------------------------------------------------------------------------------ play
def display_problem() -> str | None:
    """Why no window can be opened here, or ``None`` when a display looks available."""
    driver = os.environ.get("SDL_VIDEODRIVER", "")
    if driver in ("dummy", "offscreen"):
        return f"SDL_VIDEODRIVER={driver} draws into memory only"
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        return "neither DISPLAY nor WAYLAND_DISPLAY is set"
    return None


def play_loop(env: Any, window: Any, seed: int, tile_size: int = 32) -> None:
    """Run a keyboard session: ``window.wait_key()`` gives pygame key names, ``window.show`` draws frames."""
    from minibehavior_abil.env.actions import Action
    from minibehavior_abil.env.render import render_frame

    def show(text: str) -> None:
        window.show(render_frame(env.world, tile_size), caption=f"{text}  |  {env.task.description}")

    _, info = env.reset(seed=seed)
    done = False
    show("reset")
    while (key := window.wait_key()) != "escape":
        if key == "r":
            _, info = env.reset(seed=seed)
            done = False
            typer.echo("reset")
            show("reset")
            continue
        if key not in KEYS or done:
            typer.echo("episode over: r resets, Esc quits" if done else f"key {key!r} does nothing")
            continue
        action = Action[KEYS[key]]
        _, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
        status = "ok" if info["action_done"] else "failed"
        line = (
            f"step {env.step_count}: {action.name} ({status})  success={info['success']}  "
            f"goal_fraction={info['goal_fraction']:.2f}" + ("  [truncated]" if truncated else "")
        )
        typer.echo(line)
        show(line)


def _start_display() -> Any:
    """Initialise pygame's display and return the module; exit 1 when no real window can be opened."""
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    try:
        import pygame
    except ImportError as exc:
        fail(f"play needs pygame (pip install pygame-ce): {exc}", 1)
    try:  # SDL silently falls back to an invisible "offscreen" driver when the display cannot be reached
        pygame.display.init()
        driver = pygame.display.get_driver()
    except pygame.error as exc:
        fail(f"no display available for a window ({exc})", 1)
    if driver in ("offscreen", "dummy"):
        pygame.display.quit()
        fail(f"no display available for a window (SDL chose the {driver!r} video driver)", 1)
    return pygame


def play_command(
    task: TaskName,
    variant: VariantOption = None,
    seed: Annotated[int, typer.Option(help="Layout seed (r resets to it).")] = 0,
    tile_size: TileSize = 32,
) -> None:
    """Play a task with the keyboard in a window; prints each action, success and goal_fraction.

    Keys: arrows left/right turn, up moves forward; 0/1/2 pickup_0..2; 3/4/5 drop_0..2; i drop_in; t toggle;
    o open; c close; k cook; s slice; r reset; Esc quits. Needs a display (exit code 1 without one).

    Example: `abil-bench play making_tea --variant gen --seed 4`.
    """
    key, variant = resolve_task(task, variant)
    problem = display_problem()
    if problem is not None:
        fail(f"no display available for a window ({problem}); try `abil-bench render` instead", 1)
    from minibehavior_abil.env.household import HouseholdEnv
    from minibehavior_abil.env.render import HumanWindow

    pygame = _start_display()
    env = HouseholdEnv(key, variant)
    window = HumanWindow(f"{env.task.gym_id} (seed {seed})")
    try:
        play_loop(env, window, seed, tile_size)
    except pygame.error as exc:
        fail(f"cannot open a window: {exc}", 1)
    finally:
        window.close()


def register(app: typer.Typer) -> None:
    """Add ``render`` and ``play`` to the ``abil-bench`` app."""
    app.command("render")(render_command)
    app.command("play")(play_command)
