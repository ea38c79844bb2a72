"""The ``crankfe`` command line (Typer): one module per command group.

* :mod:`crankfe.cli._app`: the application, exit codes, ``load``/``build``/``fail``/``console``;
* :mod:`crankfe.cli.model`: ``check``, ``modal``, ``show``, ``schema``;
* :mod:`crankfe.cli.firing`: ``firing``, ``sweep``, ``run``;
* :mod:`crankfe.cli.frf`: ``frf``, ``correlate``, ``update``, ``plot``;
* :mod:`crankfe.cli.runup`: ``runup``;
* :mod:`crankfe.cli.export`: ``export`` (NASTRAN bulk data);
* :mod:`crankfe.cli.diff`: ``diff``;
* :mod:`crankfe.cli.optimize`: ``optimize``;
* :mod:`crankfe.cli.progress`: the progress display on a terminal.

Importing the package registers every command on :data:`app`.
"""

from __future__ import annotations

from . import model  # first: check, modal, show, schema lead the --help list

# isort: split
from . import diff, export, firing, frf, optimize, runup
from ._app import EXIT_ANALYSIS, EXIT_INPUT, app, main

__all__ = [
    "EXIT_ANALYSIS", "EXIT_INPUT", "app", "diff", "export", "firing", "frf", "main", "model",
    "optimize", "runup",
]  # fmt: skip
