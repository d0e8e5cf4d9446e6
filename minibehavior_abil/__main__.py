"""``python -m minibehavior_abil`` runs the ``abil-bench`` command line."""

from minibehavior_abil.cli import main

main()
