"""The simulator: world state, actions, predicates, dynamics, sampler, observations, rendering."""
