"""Demonstration data: episode records, rollouts and Minari datasets.

* :mod:`~minibehavior_abil.data.episode`: the :class:`Episode` record (what one rollout produced, with the
  privileged labels kept apart) and helpers to stack episodes into padded batches;
* :mod:`~minibehavior_abil.data.rollout`: :func:`record_episode` steps an environment with an actor;
* :mod:`~minibehavior_abil.data.demos`: demonstration datasets stored as local Minari datasets (write, load,
  cache with atomic publication and corruption checks).

Only the records are imported here; the Minari layer (which imports ``minari`` and ``h5py``) is loaded when
:mod:`minibehavior_abil.data.demos` is imported.
"""

from __future__ import annotations

from minibehavior_abil.data.episode import Episode, EpisodeBatch, stack_episodes

__all__ = ["Episode", "EpisodeBatch", "stack_episodes"]
