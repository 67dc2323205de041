"""Where the cells of a sweep run: local spawned processes or a Dask distributed cluster.

The sweep (:mod:`shallowmass.tables.sweep`) hands over a picklable job per cell; this
module starts and ends the workers: single-threaded BLAS/numba in each (two workers x two
threads on 2 shared cores ran a cell 2-9x slower, docs/tables.md), Ctrl-C handled by the
parent alone, workers that end with the parent (even on SIGKILL), and a Dask cluster
asked whether it sees the cache directory. Nothing here imports the solver.
"""
from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing
import os
import pathlib
import time
import warnings

from ..errors import CacheWarning, InputError

_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


@contextlib.contextmanager
def _single_thread_env():
    """Set the thread variables to 1 while worker processes are started.

    They must be in the environment before a worker imports numpy (OpenBLAS reads them
    once, at load) and numba: a forked worker inherits a parent that has already loaded
    both with one thread per core, and on 2 shared cores two workers x 2 threads each
    ran a cell 2-9x slower (measured: docs/tables.md). Workers are therefore spawned,
    with these variables set, and the parent's environment is restored afterwards."""
    saved = {v: os.environ.get(v) for v in _THREAD_VARS}
    for v in _THREAD_VARS:
        os.environ[v] = "1"
    try:
        yield
    finally:
        for v, val in saved.items():
            if val is None:
                os.environ.pop(v, None)
            else:
                os.environ[v] = val


def _worker_init():
    # belt and braces (e.g. a pool created by the caller): numba's runtime thread count
    for var in _THREAD_VARS:
        os.environ.setdefault(var, "1")
    import signal
    import sys

    if "numba" in sys.modules:
        sys.modules["numba"].set_num_threads(1)
    # Ctrl-C reaches the whole process group: the parent handles it (one line, exit 130)
    # and ends the workers; without this each worker printed its own traceback
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _exit_with_parent()


def _exit_with_parent():
    """End this worker when the process that started it dies (SIGKILL included), instead
    of computing on under PID 1: Linux delivers SIGKILL on the parent's death
    (PR_SET_PDEATHSIG); everywhere a daemon thread also waits on the parent's sentinel
    (a pipe that closes with the parent) and leaves with os._exit."""
    import threading

    parent = multiprocessing.parent_process()
    ppid = os.getppid()
    try:
        import ctypes
        import signal

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):
        pass
    if os.getppid() != ppid or (parent is not None and not parent.is_alive()):
        os._exit(1)  # the parent died before the request took effect

    def watch():
        if parent is not None:
            from multiprocessing.connection import wait

            wait([parent.sentinel])
        else:  # not started by multiprocessing: poll the parent id
            while os.getppid() == ppid:
                time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, name="shallowmass-parent-watch", daemon=True).start()



def run_local(job, todo, workers, *, results, bar):
    """Run ``job(cell)`` for every cell of ``todo`` in local spawned processes.

    On any exception (a failed cell, Ctrl-C) the queued cells are cancelled and the
    workers ended at once, instead of waiting for the whole sweep in the executor's
    shutdown.

    Parameters
    ----------
    job : callable
        Picklable ``job(cell) -> result`` (solves and caches the cell in the worker).
    todo : list
        The cells.
    workers : int or None
        Processes (None: os.cpu_count()).
    results : dict
        Filled with cell -> result as they arrive.
    bar : tqdm.tqdm
        Progress bar, one step per cell.
    """
    ctx = multiprocessing.get_context("spawn")
    pool = cf.ProcessPoolExecutor(max_workers=workers or os.cpu_count(), mp_context=ctx,
                                  initializer=_worker_init)
    try:
        with _single_thread_env():  # the workers are spawned by submit()
            futures = {pool.submit(job, cell): cell for cell in todo}
        for fut in cf.as_completed(futures):
            results[futures[fut]] = fut.result()
            bar.update()
    except BaseException:
        procs = list(getattr(pool, "_processes", {}).values())  # not public: no other handle
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in procs:
            with contextlib.suppress(Exception):
                proc.terminate()
        for proc in procs:
            with contextlib.suppress(Exception):
                proc.join(5.0)
        raise
    pool.shutdown(wait=True)


def _probe_cache(path, token):
    """On a worker: does this host see the client's cache directory (the token file)?"""
    import socket

    return socket.gethostname(), (pathlib.Path(path) / token).is_file()


def run_dask(job, todo, scheduler, *, results, bar, timeout, cache, keep):
    """Run the cells of ``todo`` on a Dask distributed cluster.

    Parameters
    ----------
    job : callable
        ``job(cache_dir)`` -> the picklable task ``task(cell) -> result``, writing the
        cell to ``cache_dir`` on the worker (None: not at all).
    todo : list
        The cells.
    scheduler : str or distributed.Client
        Scheduler address, or a client (not closed here).
    results : dict
        Filled with cell -> result as they arrive.
    bar : tqdm.tqdm
        Progress bar.
    timeout : float
        Seconds [s] to wait for the scheduler and for its first worker.
    cache : pathlib.Path or None
        The client's cache directory; the workers write to it if they all see it
        (:func:`shared_cache`), else ``keep(cell, result)`` writes each cell here.
    keep : callable
        ``keep(cell, result)``: the client-side cache write.

    Raises
    ------
    InputError
        Without Dask installed, when no scheduler answers or no worker comes in time.
    """
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise InputError(f"scheduler = {scheduler!r} needs Dask: install the extra with "
                         "`pip install 'shallowmass[dask]'`") from None
    own = not hasattr(scheduler, "submit")
    if own:
        try:
            client = Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError) as exc:
            raise InputError(f"scheduler = {scheduler!r}: no Dask scheduler answered within {timeout:g} s "
                             f"({type(exc).__name__}); check the address or raise --scheduler-timeout") from None
    else:
        client = scheduler
    try:
        try:
            client.wait_for_workers(1, timeout=timeout)
        except TimeoutError:
            n = len(client.scheduler_info().get("workers", {}))
            raise InputError(f"scheduler = {client.scheduler.address!r} has {n} workers after waiting "
                             f"{timeout:g} s for the first; start workers (`dask worker "
                             f"{client.scheduler.address}`) or raise --scheduler-timeout") from None
        worker_cache = cache
        if cache is not None:
            worker_cache = shared_cache(client, cache)
        task = job(worker_cache)
        futures = [client.submit(task, cell, pure=False) for cell in todo]
        index = {f.key: cell for f, cell in zip(futures, todo)}
        for fut in as_completed(futures):
            cell = index[fut.key]
            results[cell] = fut.result()
            if cache is not None and worker_cache is None:  # the workers cannot write it: we do
                keep(cell, results[cell])
            bar.update()
    finally:
        if own:
            client.close()


def shared_cache(client, cache):
    """``cache`` if every Dask worker sees it, else None with a CacheWarning.

    A token file is written there and every worker is asked whether it sees it; if one
    does not, the cells are written by the client as they arrive.

    Parameters
    ----------
    client : distributed.Client
    cache : pathlib.Path
        The client's (absolute) cache directory.

    Returns
    -------
    pathlib.Path or None

    Warns
    -----
    CacheWarning
        When some worker does not see the directory.
    """
    import secrets

    token = f".shallowmass-probe-{secrets.token_hex(8)}"
    probe = pathlib.Path(cache) / token
    probe.write_text("probe\n", encoding="utf-8")
    try:
        seen = client.run(_probe_cache, str(cache), token)
    finally:
        with contextlib.suppress(OSError):
            probe.unlink()
    blind = [addr for addr, (_, ok) in seen.items() if not ok]
    if not blind:
        return cache
    warnings.warn(f"cache {cache} is not visible from {len(blind)} of {len(seen)} Dask workers (e.g. "
                  f"{blind[0]}, host {seen[blind[0]][0]}): it is not a shared directory; the cells are "
                  "written by this process as they arrive", CacheWarning, stacklevel=3)
    return None
