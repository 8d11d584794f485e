"""The garbage collector's thresholds while slabtrack works through many Python objects:
a command (its imports) and the first run's compile of the step loop (numba's typing and
lowering)."""

from __future__ import annotations

import gc
import threading
from collections.abc import Iterator
from contextlib import contextmanager

THRESHOLDS = (20_000, 10, 10)
"""The collector's thresholds while a command runs or the step loop compiles (Python's
default: 700, 10, 10).  A command imports numba, scipy, xarray and pandas, a few hundred
thousand objects, and with the default the collector goes over them again and again, the
oldest generation included; numba's compile makes as many again.  The youngest generation
is collected every 20 000 allocations, so a full collection comes about every 2.4 million
(the default: 85 000; both subject to Python's rule that it waits until the objects
surviving into the oldest generation have grown by a quarter).  Cyclic garbage that lives
through two collections waits longer: measured, 45 isolation figures drawn in one process
after these imports peaked at 335 MB against 296 MB with the default (no full collection
against 10).  What it saves, measured alternately 8 times each: 1.72 -> 1.52 s of a second
`slabtrack run`, 2.55 -> 2.20 s of `slabtrack isolation --no-passby`; and of a first
`slabtrack run` (4 times), 10.6 -> 9.9 s by the compile's share alone.  Collecting the oldest
generation every second collection of the middle one (about 440 000 allocations) kept less
of it (1.66 and 2.33 s)."""


@contextmanager
def fewer_collections() -> Iterator[None]:
    """The collector at :data:`THRESHOLDS` inside the block, at the caller's outside.  The
    thresholds are the process's: with blocks in several threads, the first to enter saves
    the caller's and the last to leave restores them."""
    global _inside, _saved
    with _lock:
        if _inside == 0:
            _saved = gc.get_threshold()
            gc.set_threshold(*THRESHOLDS)
        _inside += 1
    try:
        yield
    finally:
        with _lock:
            _inside -= 1
            if _inside == 0:
                gc.set_threshold(*_saved)


_lock = threading.Lock()
_inside = 0  # blocks open, in all threads
_saved = gc.get_threshold()  # the caller's thresholds, while a block is open
