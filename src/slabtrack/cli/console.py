"""The two consoles of the command line: results on stdout, messages on stderr.

Every command prints through ``console.out`` and ``console.err`` (looked up when it
prints, so that a test or an embedding program can replace them).
"""

from rich.console import Console

out = Console(soft_wrap=True)
"""Results: tables, summaries, the files written."""

err = Console(stderr=True, soft_wrap=True)
"""Messages: warnings, errors, progress bars."""


COMPILING = "compiling the solver for this machine, first run only"
"""What a command says before a run that compiles the step loop."""


def say_if_compiling(backend: str) -> None:
    """One line on ``err`` before a run that will compile the step loop (the first run
    after an install; ``solver.backend = "numba"``)."""
    if backend != "numba":
        return
    from slabtrack.solver.driver import compiled_and_cached

    if not compiled_and_cached():
        err.print(COMPILING, markup=False, highlight=False)
