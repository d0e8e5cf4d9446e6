"""The finite-state machine of a task: grounding a knowledge base over a task's objects, initial states."""
