"""Compiling the step loop on two cores, the first time.

numba compiles :func:`~slabtrack.solver.kernel.run_steps` on the first run after an
install (its on-disk cache then serves every later run).  Its callees are separate
functions, each compiled and cached on its own before the loop that calls them, and a
second process can compile some of them while this one compiles the others: the
recorder of the moments from element equilibrium (a third of the callees' work) goes to a helper
process, the band solves, the contact and the other recorder are compiled here, and the
step loop itself, compiled last, finds them all in the cache.  The helper is started with
the run's setup (:func:`get_ready`), so that its own start, numba's import, is done by
the time its work is known.

Each callee is compiled for the argument types the step loop calls it with, read here
from the loop's own arguments (:func:`callee_signatures`).  Should one of them not be the
loop's (a changed call), the loop compiles that callee again itself: slower, never wrong
(``tests/test_startup.py`` fails then).  The helper's failure, or its absence, costs time
only.
"""

from __future__ import annotations

import atexit
import os
import pickle
import subprocess
import sys
import threading
from contextlib import suppress
from importlib import import_module

import numpy as np
from numba import typeof, types

from slabtrack._collector import fewer_collections

HELPER_TIMEOUT = 120.0
"""Seconds to wait for the helper process before compiling without it."""


def callee_signatures(args: tuple) -> tuple[list, list]:
    """The step loop's callees and their argument types for its arguments ``args`` (those
    of :func:`~slabtrack.solver.kernel.run_steps`): ``(helper, here)``, two lists of
    ``(module, function, argument types)``: the recorder of the moments in the helper (with
    the helper's start, about as long as all the others here)."""
    _, _, track, motion, _, contact, state, recorder, moments = args
    f8, i8, flag = types.float64, types.int64, types.boolean
    vector = typeof(np.zeros(1))  # the loop's work arrays
    index = typeof(np.zeros(1, dtype=np.int64))
    state_t, band_t = typeof(state), typeof(track.band)
    helper = [
        ("slabtrack.solver.recording", "record_moments",
         (state_t, vector, f8, f8, typeof(motion), typeof(moments),
          typeof(recorder.deflection_idx), typeof(recorder.envelope), i8, flag)),
    ]  # fmt: skip
    here = [
        ("slabtrack.solver.recording", "record_state",
         (state_t, vector, f8, typeof(recorder), i8, flag)),
        ("slabtrack.solver.grouped", "forward_grouped", (band_t, *[vector] * 4)),
        ("slabtrack.solver.grouped", "back_grouped_update",
         (band_t, vector, vector, vector, vector, typeof(track.newmark))),
        ("slabtrack.solver.banded", "forward_substitution_decaying",
         (typeof(track.factor), vector, index, vector, f8)),
        ("slabtrack.solver.kernel", "solve_contact",
         (vector, vector, typeof(np.zeros((1, 1))), f8, f8, typeof(contact.max_iter),
          typeof(np.zeros((1, 1))), vector, vector, vector)),
        ("slabtrack.solver.kernel", "_add_point_force",
         (vector, f8, f8, f8, typeof(track.rail_el), vector)),
        ("slabtrack.solver.kernel", "_foundation_force",
         (vector, vector, typeof(track.foundation_k), typeof(track.foundation_c), types.intp)),
    ]  # fmt: skip
    return helper, here


def compile_callees(signatures: list) -> None:
    """Compile each ``(module, function, argument types)`` (and cache it).  Warming only
    saves time: a signature numba rejects is skipped, and the step loop compiles that
    callee itself."""
    for module, name, argtypes in signatures:
        try:
            getattr(import_module(module), name).compile(argtypes)
        except Exception:  # noqa: BLE001, S112 - the loop's own compile says what is wrong
            continue


def get_ready() -> None:
    """Start the helper process now, before its work is known, unless one is waiting
    already: it imports numba while this process sets the run up, and the next
    :func:`compile_on_two_cores` gives it its work.  At most one waits per process; one
    never given work is stopped when this process ends."""
    global _waiting
    with _lock:
        _waiting = _running_or_new(_waiting)


def compile_on_two_cores(args: tuple) -> None:
    """Compile the step loop's callees for ``args``, half in the helper process (the one
    :func:`get_ready` started, or a new one); the step loop's first call then compiles only
    itself.

    The two processes compile disjoint sets of functions (they share only a few small
    ones, with the same argument types, which numba's cache writes the same way twice).
    The helper is stopped on any exit from here, an interrupt included.
    """
    global _waiting
    helper, here = callee_signatures(args)
    with _lock:
        process, _waiting = _waiting, None
    try:
        process = _running_or_new(process)
        if process is not None:
            try:
                message = pickle.dumps(helper)
                with process.stdin:
                    process.stdin.write(message)
            except Exception:  # noqa: BLE001 - the helper died: all of it here
                stop_helper(process)
                process = None
        compile_callees(here if process is not None else helper + here)
        if process is not None:
            process.wait(timeout=HELPER_TIMEOUT)
    except subprocess.TimeoutExpired:
        pass  # the step loop compiles what the helper has not cached
    finally:
        stop_helper(process)


_waiting: subprocess.Popen | None = None
"""The helper :func:`get_ready` started, until a compile takes it."""

_lock = threading.Lock()


def _running_or_new(process: subprocess.Popen | None) -> subprocess.Popen | None:
    """``process`` while it runs; else a new helper, the ended one reaped and its input
    closed."""
    if process is not None and process.poll() is None:
        return process
    stop_helper(process)
    return _start_helper()


def _start_helper() -> subprocess.Popen | None:
    """A new helper process (None on one core or where it cannot be started): it reads
    its work from its input, to the end, and compiles it."""
    if _cores() <= 1:
        return None
    try:
        return subprocess.Popen([sys.executable, "-m", __name__], stdin=subprocess.PIPE,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    except Exception:  # noqa: BLE001 - no second process: all of it here
        return None


def _cores() -> int:
    """The cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def stop_helper(process: subprocess.Popen | None) -> None:
    """End ``process`` if it still runs, reap it and close its input."""
    if process is None:
        return
    if process.poll() is None:
        process.kill()
        process.wait()
    if process.stdin is not None and not process.stdin.closed:
        with suppress(OSError):
            process.stdin.close()


@atexit.register
def _stop_waiting() -> None:
    """At this process's end: the helper no compile took."""
    stop_helper(_waiting)


if __name__ == "__main__":  # the helper: compile what the parent sends on stdin (if any)
    work = sys.stdin.buffer.read()
    with fewer_collections():
        compile_callees(pickle.loads(work) if work else [])
    # its work is in numba's cache, each file written whole; the parent waits for this
    # process's end, which the interpreter's own shutdown (numba's, LLVM's) delayed 0.3 s
    os._exit(0)
