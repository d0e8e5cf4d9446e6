"""Experts: breadth-first navigation over poses and the knowledge-driven expert that follows the task's FSM."""
