"""Console entry point: import the command line inside a guard.

Importing the CLI (typer, rich) takes a tenth of a second; a Ctrl-C in that time would
otherwise end the process with a traceback instead of the CLI's exit status 130.
"""

from __future__ import annotations

import gc
import sys

COLLECTOR = (20_000, 10, 10)
"""The collector's thresholds while a command runs (Python's default: 700, 10, 10).  A
command imports numba, scipy, xarray and pandas, a few hundred thousand objects, and with
the default the collector goes over them again and again, the oldest generation included.
The youngest generation is collected every 20 000 allocations, so a full collection comes
about every 2.4 million (the default: 85 000; both subject to Python's rule that it waits
until the objects surviving into the oldest generation have grown by a quarter).  Cyclic
garbage that lives through two collections waits longer: measured, 45 isolation figures
drawn in one process after these imports peaked at 335 MB against 296 MB with the default
(no full collection against 10).  What it saves, measured alternately 8 times each: 1.72
-> 1.52 s of a second `slabtrack run`, 2.55 -> 2.20 s of `slabtrack isolation
--no-passby`.  Collecting the oldest generation every second collection of the middle one
(about 440 000 allocations) kept less of it (1.66 and 2.33 s)."""


def main() -> None:
    """Run ``slabtrack``; an interrupt while it is still loading exits 130, quietly.  The
    collector's thresholds are :data:`COLLECTOR` meanwhile, and the caller's again after
    (a test calling this in its own process)."""
    previous = gc.get_threshold()
    gc.set_threshold(*COLLECTOR)
    try:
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
    finally:
        gc.set_threshold(*previous)
