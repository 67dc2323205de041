"""BLAS threads for the solver's dense systems.

A threaded BLAS spends more time waking and synchronising its threads than computing
on the small systems of a typical solve (a few hundred to ~2000 unknowns), and on a
busy machine its spinning threads compete with everything else: measured on 2 cores
(benchmarks/bench_startup.py), the LU solves of the README ellipsoid take 0.14-1.9 s
with OpenBLAS's default threads and a steady 0.06 s with one. Systems above
SINGLE_THREAD_MAX_UNKNOWNS keep the library's default threads, where they pay off.
"""
from __future__ import annotations

import contextlib

#: largest system size [unknowns] solved with one BLAS thread
SINGLE_THREAD_MAX_UNKNOWNS = 2000


def blas_threads_for(n_unknowns: int):
    """Context manager that limits BLAS to one thread for a small dense system.

    Parameters
    ----------
    n_unknowns : int
        Size of the linear system [unknowns], >= 0.

    Returns
    -------
    contextlib.AbstractContextManager
        ``threadpoolctl.threadpool_limits(limits=1, user_api="blas")`` for
        ``n_unknowns <= SINGLE_THREAD_MAX_UNKNOWNS``; a no-op context above (the
        library's default threads pay off there) and when threadpoolctl is missing.
    """
    if n_unknowns > SINGLE_THREAD_MAX_UNKNOWNS:
        return contextlib.nullcontext()
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - a declared dependency
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")
