"""Reporting: leaderboard rows, the paper's numbers, markdown, figures, and the generated docs pages."""
