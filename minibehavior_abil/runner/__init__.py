"""The runner: plan a suite into jobs, run them on an executor, cache every step (resumable)."""
