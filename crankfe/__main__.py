"""``python -m crankfe``: the command line."""

from crankfe.cli import main

main()
