"""Knowledge bases: the shared domain, per-task FSM files, their syntax, terms and parsed model."""
