"""The ABIL paper's Mini-BEHAVIOR results (KDD 2025) as data.

``abil_paper_minibehavior.csv`` holds the paper's numbers; ``compositional_variants.csv`` says which of our
variants each compositional setting ("Open 2", "Throw 3") evaluates. Read both with
:mod:`minibehavior_abil.reporting.paper`. ``paper_horizons.csv`` holds the paper's evaluation horizons
(``MAX_STEPS``), read with :mod:`minibehavior_abil.paper.horizons`; ``paper_actions.csv`` the action subsets
of the paper's BC/DT scripts, read with :mod:`minibehavior_abil.paper.actions`.
"""
