"""The ABIL paper's Mini-BEHAVIOR results (KDD 2025), shipped as ``abil_paper_minibehavior.csv``.

Read it with :func:`minibehavior_abil.reporting.leaderboard.load_paper_results`.
"""
