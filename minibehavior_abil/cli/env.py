"""``abil-bench list | validate | render | play``: browse, check, draw and play the household tasks.

None of these commands imports torch; ``list`` and ``validate`` only read the YAML files (``validate`` also
samples layouts with the engine).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

#: Keyboard of ``play`` (as in Mini-BEHAVIOR's manual_control.py), pygame key name -> action name.
KEYS: dict[str, str] = {
    "left": "left", "right": "right", "up": "forward", "0": "pickup_0", "1": "pickup_1", "2": "pickup_2",
    "3": "drop_0", "4": "drop_1", "5": "drop_2", "i": "drop_in", "t": "toggle", "o": "open", "c": "close",
    "k": "cook", "s": "slice",
}  # fmt: skip


def _fail(message: str, code: int = 2) -> typer.Exit:
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(code)


def resolve_task(task: str, variant: str | None) -> tuple[str, str]:
    """A task key, gym name (``SortingBooks``) or gym id plus an optional variant -> ``(key, variant)``.

    Raises:
        typer.Exit: (code 2) unknown task or variant, after printing the valid choices.
    """
    from minibehavior_abil.spec.registry import scan_tasks
    from minibehavior_abil.spec.task import BASE

    scan = scan_tasks()
    specs = scan.specs
    by_id = {spec.gym_id: spec for spec in specs}
    by_name = {spec.name: spec.key for spec in specs if spec.variant == BASE}
    broken = next((b for b in scan.broken if task in (b.key, *(i for i, _ in b.gym_ids))), None)
    if broken is not None:
        raise _fail(broken.error.format())
    if task in by_id:
        key, variant = by_id[task].key, variant or by_id[task].variant
    elif task in scan.task_keys() or task in by_name:
        key = by_name.get(task, task)
    else:
        raise _fail(f"unknown task {task!r} (valid choices: {', '.join(scan.task_keys())})")
    variants = [spec.variant for spec in specs if spec.key == key]
    variant = variant or BASE
    if variant not in variants:
        raise _fail(f"unknown variant {variant!r} of {key} (valid choices: {', '.join(variants)})")
    return key, variant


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
            raise _fail(f"unknown action {token!r} (valid choices: {', '.join(Action.__members__)})")
    return out


# ------------------------------------------------------------------------------------------------ list
def list_command(
    as_json: Annotated[
        bool, typer.Option("--json", help="Print one JSON object per (task, variant).")
    ] = False,
    suite: Annotated[
        str, typer.Option(help="List this suite's tasks (tasks/suites/<name>.yaml), e.g. babyai.")
    ] = "minibehavior",
) -> None:
    """List every task with its variants, gym ids, grid size, objects and horizon.

    Task files that do not load are named on stderr (exit code 0: the healthy tasks are listed).
    Examples: `abil-bench list`, `abil-bench list --suite babyai`, `abil-bench list --json | jq '.[].gym_id'`.
    """
    specs = _suite_specs(suite)
    if as_json:
        rows = [
            {
                "task": s.key,
                "variant": s.variant,
                "gym_id": s.gym_id,
                "width": s.width,
                "height": s.height,
                "rooms": [getattr(s, "rows", 1), getattr(s, "cols", 1)],
                "max_steps": s.max_steps,
                "objects": getattr(s, "layout_summary", None) or dict(s.objects),
                "description": s.description,
            }
            for s in specs
        ]
        typer.echo(json.dumps(rows, indent=2))
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{suite}: {len({s.key for s in specs})} tasks, {len(specs)} environments")
    for column in ("task", "variants", "gym ids", "grid", "objects (base)", "max_steps"):
        table.add_column(column, overflow="fold")
    for key in dict.fromkeys(s.key for s in specs):
        group = [s for s in specs if s.key == key]
        grids = dict.fromkeys(f"{s.width}x{s.height}" for s in group)
        steps = dict.fromkeys(str(s.max_steps) for s in group)
        table.add_row(
            key,
            ", ".join(s.variant for s in group),
            "\n".join(s.gym_id for s in group),
            " / ".join(grids),
            _objects_text(group[0]),
            " / ".join(steps),
        )
    Console(width=None if sys.stdout.isatty() else 200).print(table)


def _suite_specs(suite: str) -> list:
    """The specs to list: every Mini-BEHAVIOR task file (broken ones named on stderr), or the suite's tasks."""
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.registry import scan_tasks
    from minibehavior_abil.spec.suite import Environment, load_suite

    try:
        loaded = load_suite(suite)
    except SpecError as error:
        if suite != "minibehavior":  # the default listing survives a broken task file (it names it below)
            raise _fail(str(error)) from None
        loaded = None
    if loaded is None or loaded.environment.tasks == Environment().tasks:  # every task file of the module
        scan = scan_tasks()
        for broken in scan.broken:
            typer.echo(f"broken task file: {broken.error.format()}", err=True)
        if scan.broken:
            typer.echo(
                f"{len(scan.broken)} task file(s) not loaded; `abil-bench validate` lists every problem",
                err=True,
            )
        return scan.specs
    tasks = loaded.environment.task_module()
    return [tasks.load_task(key, variant) for key in loaded.tasks for variant in tasks.variant_names(key)]


def _objects_text(spec: Any) -> str:
    """What a spec places: its own ``layout_summary`` (BabyAI), else the category counts (Mini-BEHAVIOR)."""
    summary = getattr(spec, "layout_summary", None)
    if summary is not None:
        return summary
    return " ".join(f"{cat}×{n}" if n > 1 else cat for cat, n in spec.objects)


# ------------------------------------------------------------------------------------------------ validate
def validate_command(
    paths: Annotated[
        list[Path] | None,
        typer.Argument(help="Files or folders to check (default: all of tasks/ and knowledge/)."),
    ] = None,
) -> None:
    """Check task, catalog, suite and knowledge YAML files; print one line per error.

    Task files are also sampled (seeds 0-2 for every variant) to catch impossible placements. Exit code 2 when
    any file has errors, 0 otherwise.

    Examples: `abil-bench validate`, `abil-bench validate tasks/making_tea.yaml`, `abil-bench validate knowledge/`.
    """
    from minibehavior_abil.env.checks import validate_paths
    from minibehavior_abil.spec.checks import default_paths, expand_paths

    files = expand_paths(paths) if paths else default_paths()
    errors = validate_paths(files, note=lambda line: typer.echo(f"note: {line}"))
    for error in errors:
        typer.echo(error.format().replace("\n", " "))
    typer.echo(f"{len(files)} files checked, {len(errors)} errors")
    raise typer.Exit(2 if errors else 0)


# ------------------------------------------------------------------------------------------------ render
def _demo_episode(path: str, index: int) -> tuple[str, str, int, list[int]]:
    from minibehavior_abil.data import demos

    try:
        task, variant, seed, actions = demos.load_episode_actions(path, index)
    except Exception as exc:  # any unreadable or foreign file: one line, no traceback
        raise _fail(f"cannot read episode {index} of {path}: {type(exc).__name__}: {exc}") from None
    return task, variant, int(seed), [int(a) for a in actions]


def render_command(
    task: Annotated[
        str | None, typer.Argument(help="Task key (sorting_books), gym name or gym id; omit with --demo.")
    ] = None,
    *,
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Output file: .png (one frame) or .gif (the sequence).")
    ],
    variant: Annotated[str | None, typer.Option(help="Variant (base, gen, n3, ...).")] = None,
    seed: Annotated[int, typer.Option(help="Layout seed of reset().")] = 0,
    actions: Annotated[
        str | None, typer.Option(help='Actions to play, e.g. "forward,left,pickup_0".')
    ] = None,
    random: Annotated[int | None, typer.Option("--random", help="Play N uniformly random actions.")] = None,
    demo: Annotated[
        str | None,
        typer.Option(help="Replay an episode of a demonstration dataset (its directory or dataset id)."),
    ] = None,
    index: Annotated[int, typer.Option(help="Episode index in the --demo file.")] = 0,
    tile_size: Annotated[int, typer.Option(help="Pixels per cell.")] = 32,
    fps: Annotated[float, typer.Option(help="GIF frames per second.")] = 4.0,
    highlight: Annotated[bool, typer.Option(help="Lighten the agent's 7x7 view.")] = False,
    legend: Annotated[
        bool, typer.Option("--legend", help="Add a strip naming the agent and every category with its look.")
    ] = False,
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
    import imageio.v3 as iio
    import numpy as np

    from minibehavior_abil.env.household import HouseholdEnv
    from minibehavior_abil.env.legend import with_legend
    from minibehavior_abil.env.render import render_frame
    from minibehavior_abil.env.sampler import SamplingError

    if out.suffix.lower() not in (".png", ".gif"):
        raise _fail(f"--out must end in .png or .gif, got {out.name!r}")
    if demo is not None:
        task, variant, seed, steps = _demo_episode(demo, index)
    else:
        steps = parse_actions(actions) if actions else []
    if task is None:
        raise _fail("give a TASK (or --demo); `abil-bench list` shows the tasks")
    key, variant = resolve_task(task, variant)
    env = HouseholdEnv(key, variant)
    try:
        _, info = env.reset(seed=seed)
    except SamplingError as exc:
        raise _fail(str(exc)) from None
    if random is not None:
        steps += [int(a) for a in np.random.default_rng(seed).integers(env.action_space.n, size=random)]

    def draw() -> np.ndarray:
        frame = render_frame(env.world, tile_size, highlight)
        return with_legend(frame, env.world, max(16, tile_size * 3 // 4)) if legend else frame

    frames = [draw()]
    for action in steps:
        _, _, terminated, truncated, info = env.step(action)
        frames.append(draw())
        if terminated or truncated:
            break
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        if out.suffix.lower() == ".png":
            iio.imwrite(out, frames[-1])
        else:
            iio.imwrite(out, np.stack(frames), duration=1000.0 / fps, loop=0)
    except OSError as exc:
        raise _fail(f"cannot write {out}: {exc}") from None
    typer.echo(
        f"wrote {out} ({len(frames)} frame(s) of {env.task.gym_id}, seed {seed}; "
        f"success={info['success']}, goal_fraction={info['goal_fraction']:.2f})"
    )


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


def play_command(
    task: Annotated[str, typer.Argument(help="Task key (sorting_books), gym name or gym id.")],
    variant: Annotated[str | None, typer.Option(help="Variant (base, gen, n3, ...).")] = None,
    seed: Annotated[int, typer.Option(help="Layout seed (r resets to it).")] = 0,
    tile_size: Annotated[int, typer.Option(help="Pixels per cell.")] = 32,
) -> None:
    """Play a task with the keyboard in a window; prints each action, success and goal_fraction.

    Keys: arrows left/right turn, up moves forward; 0/1/2 pickup_0..2; 3/4/5 drop_0..2; i drop_in; t toggle;
    o open; c close; k cook; s slice; r reset; Esc quits. Needs a display (exit code 1 without one).

    Example: `abil-bench play making_tea --variant gen --seed 4`.
    """
    key, variant = resolve_task(task, variant)
    problem = display_problem()
    if problem is not None:
        raise _fail(f"no display available for a window ({problem}); try `abil-bench render` instead", 1)
    from minibehavior_abil.env.household import HouseholdEnv
    from minibehavior_abil.env.render import HumanWindow

    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    try:
        import pygame
    except ImportError as exc:
        raise _fail(f"play needs pygame (pip install pygame-ce): {exc}", 1) from None
    try:  # SDL silently falls back to an invisible "offscreen" driver when the display cannot be reached
        pygame.display.init()
        driver = pygame.display.get_driver()
    except pygame.error as exc:
        raise _fail(f"no display available for a window ({exc})", 1) from None
    if driver in ("offscreen", "dummy"):
        pygame.display.quit()
        raise _fail(f"no display available for a window (SDL chose the {driver!r} video driver)", 1)
    env = HouseholdEnv(key, variant)
    window = HumanWindow(f"{env.task.gym_id} (seed {seed})")
    try:
        play_loop(env, window, seed, tile_size)
    except pygame.error as exc:
        raise _fail(f"cannot open a window: {exc}", 1) from None
    finally:
        window.close()


def register(app: typer.Typer) -> None:
    """Add ``list``, ``validate``, ``render`` and ``play`` to the ``abil-bench`` app."""
    app.command("list")(list_command)
    app.command("validate")(validate_command)
    app.command("render")(render_command)
    app.command("play")(play_command)
