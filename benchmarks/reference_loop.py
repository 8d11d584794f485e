"""The machine's reference: a naive compiled loop of the same size as the step loop.

Per step: one 15-wide band matrix-vector product and a forward and a back substitution
with a 7-wide band (bandwidth 7, as the floating slab's 4 DOFs a node give), written the
plain way (row storage, one loop per operation, numba with default options).  Its time
per DOF and step tells how fast this machine is today; ``benchmarks/run.py`` reports the
step loop's per-DOF cost beside it, since the host's speed varies from day to day.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

BANDWIDTH = 7


@njit
def naive_steps(full, low, up, x, work, steps):  # noqa: ANN001, ANN201
    """``steps`` times: ``work = full x`` (band), ``L y = work``, ``L^T x = y``."""
    n = x.shape[0]
    bw = BANDWIDTH
    for _ in range(steps):
        for i in range(n):
            s = 0.0
            for k in range(max(0, bw - i), min(2 * bw + 1, n - i + bw)):
                s += full[i, k] * x[i - bw + k]
            work[i] = s
        for i in range(n):
            s = work[i]
            for k in range(1, min(i, bw) + 1):
                s -= low[i, k] * work[i - k]
            work[i] = s / low[i, 0]
        for i in range(n - 1, -1, -1):
            s = work[i]
            for k in range(1, min(n - 1 - i, bw) + 1):
                s -= up[i, k] * x[i + k]
            x[i] = s / up[i, 0]
    return x


def nanoseconds_per_dof_step(n: int, steps: int = 200, repeats: int = 5) -> float:
    """Median time of the naive loop per DOF and step for ``n`` DOFs (compiled first)."""
    rng = np.random.default_rng(0)
    full = rng.uniform(-0.1, 0.1, (n, 2 * BANDWIDTH + 1)) / (2 * BANDWIDTH + 1)
    low = rng.uniform(-0.1, 0.1, (n, BANDWIDTH + 1)) / BANDWIDTH
    up = rng.uniform(-0.1, 0.1, (n, BANDWIDTH + 1)) / BANDWIDTH
    low[:, 0] = up[:, 0] = 1.0  # a well-conditioned factor: the values stay normal numbers
    x, work = rng.standard_normal(n), np.zeros(n)
    naive_steps(full, low, up, x, work, 1)
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        naive_steps(full, low, up, x, work, steps)
        times.append(time.perf_counter() - started)
    return 1e9 * float(np.median(times)) / (n * steps)


if __name__ == "__main__":
    for n in (1604, 6404, 16004):
        print(n, f"{nanoseconds_per_dof_step(n):.1f} ns per DOF and step")
