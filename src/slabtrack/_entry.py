"""Console entry point: import the command line inside a guard.

Importing the CLI (typer, rich) takes a tenth of a second; a Ctrl-C in that time would
otherwise end the process with a traceback instead of the CLI's exit status 130.
"""

from __future__ import annotations

import gc
import sys

from slabtrack._collector import fewer_collections


def main() -> None:
    """Run ``slabtrack``; an interrupt while it is still loading exits 130, quietly.  The
    collector runs less often meanwhile (:func:`slabtrack._collector.fewer_collections`:
    a command's imports alone make a few hundred thousand objects)."""
    with fewer_collections():
        try:
            from slabtrack.cli import main as cli_main
        except KeyboardInterrupt:
            sys.stderr.write("interrupted\n")
            sys.exit(130)
        try:
            cli_main()
        finally:
            # The command is over and its files are closed.  Freezing the collector's
            # objects spares the interpreter's exit a full collection over every object of
            # numba, xarray, dask and pandas: 0.4 - 0.5 s of a `slabtrack run` here.
            # Objects are still released by reference counting and `atexit` still runs.
            gc.freeze()
