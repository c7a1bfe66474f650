"""``python -m frictionlab`` runs the command line."""

from frictionlab.cli import main

main()
