"""Demonstration data: episode records, rollouts and Minari datasets.

* :mod:`~minibehavior_abil.data.episode`: the :class:`~minibehavior_abil.data.episode.Episode` record (what one
  rollout produced, with the privileged labels kept apart) and helpers to stack episodes into padded batches;
* :mod:`~minibehavior_abil.data.rollout`: :func:`~minibehavior_abil.data.rollout.record_episode` steps an
  environment with an actor;
* :mod:`~minibehavior_abil.data.demos`: demonstration datasets stored as local Minari datasets (write, load,
  cache with atomic publication and corruption checks);
* :mod:`~minibehavior_abil.data.expert_episodes`: an expert run recorded as a demonstration episode.
"""
