"""``python -m crankfe.cli``: the command line."""

from crankfe.cli import main

main()
