"""Knowledge bases: the shared domain, per-task FSM files, their syntax, the parsed knowledge base."""
