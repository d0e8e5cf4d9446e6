"""Learners: behaviour cloning, Decision Transformer and ABIL (torch)."""
