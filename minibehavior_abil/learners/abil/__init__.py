"""ABIL: perception, exact abduction over the knowledge-base FSM, operator policies."""
