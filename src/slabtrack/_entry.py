"""Console entry point: import the command line inside a guard.

Importing the CLI (typer, rich) takes a tenth of a second; a Ctrl-C in that time would
otherwise end the process with a traceback instead of the CLI's exit status 130.
"""

from __future__ import annotations

import gc
import sys

COLLECT_AFTER = 20_000
"""Allocations between two collections of the youngest generation (Python's default: 700).
A command imports numba, scipy, xarray and pandas, a few hundred thousand objects, and the
default sets the collector going every 700 of them, into the older generations every 7000:
measured, 0.1 - 0.3 s of a `slabtrack run` and 0.3 - 0.4 s of `slabtrack isolation`.  The
older generations keep their default ratios, so whatever becomes garbage is still
collected, a few hundred thousand allocations later at most."""


def main() -> None:
    """Run ``slabtrack``; an interrupt while it is still loading exits 130, quietly."""
    gc.set_threshold(COLLECT_AFTER, *gc.get_threshold()[1:])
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
