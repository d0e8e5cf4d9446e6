"""The BabyAI suite's environment layer: the generic level builder, the observation adapter, registration."""
