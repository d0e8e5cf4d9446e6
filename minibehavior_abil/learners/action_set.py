"""The actions BC and DT choose among: all 15 primitives, or the paper's subset for the task (``action_set``).

Under ``action_set="paper"`` (a switch of :mod:`.switches`) the network's logits outside the task's subset
(:func:`minibehavior_abil.paper.actions.paper_actions`) are -inf in training and at run time, so the policy
never emits another action; demonstrated steps whose action lies outside it are left out of the loss (the
fit's diagnostics count them; ``paper_actions.csv`` adds the actions our tasks need, so there are none on the
fifteen tasks' demonstrations checked).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from minibehavior_abil.env.actions import Action
from minibehavior_abil.paper.actions import paper_actions, tasks_with_actions


def allowed_actions(config: Any, task: Any | None) -> np.ndarray | None:
    """bool (15,): the actions the learner may choose on ``task`` (a TaskSpec), or ``None`` for all of them.

    Raises:
        ValueError: ``action_set="paper"`` without a task, or for a task the paper did not run (one line naming
            the tasks that have a subset).
    """
    if getattr(config, "action_set", "all") != "paper":
        return None
    key = getattr(task, "key", None)
    names = paper_actions(key) if key is not None else None
    if names is None:
        raise ValueError(
            f"action_set='paper': task {key!r} has no paper action subset "
            f"(minibehavior_abil/paper/paper_actions.csv lists {', '.join(tasks_with_actions())})"
        )
    mask = np.zeros(len(Action), dtype=bool)
    mask[[Action[name].value for name in names]] = True
    return mask


def mask_from_meta(meta: dict[str, Any]) -> np.ndarray | None:
    """The mask a checkpoint's metadata stores under ``allowed_actions`` (None: all actions)."""
    allowed = meta.get("allowed_actions")
    if allowed is None:
        return None
    mask = np.zeros(len(Action), dtype=bool)
    mask[list(allowed)] = True
    return mask


def mask_meta(mask: np.ndarray | None) -> dict[str, Any]:
    """``{"allowed_actions": [...]}`` for a checkpoint's metadata (empty for all actions)."""
    return {} if mask is None else {"allowed_actions": [int(i) for i in np.flatnonzero(mask)]}
