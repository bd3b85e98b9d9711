"""One executor for every embarrassingly parallel loop (simulation, pairwise EMD, fits).

``parallel_map`` runs a picklable function over items in local worker processes, or on any
object with the ``concurrent.futures.Executor`` interface — a ``dask.distributed.Client``
qualifies — and always returns results in input order, so the outcome never depends on the
number of workers. ``spawn_seeds`` derives independent random streams from one
``random_state``, one per task, for the same reason. ``open_executor`` turns a command
line's ``--scheduler`` value into such a client: the address of a running ``dask scheduler``,
or ``local:N`` for a ``distributed.LocalCluster`` of ``N`` worker processes started (and
stopped) here.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from typing import Any, TypeVar

import numpy as np
from tqdm.auto import tqdm

from papa_analysis.errors import InputError, PapaError
from papa_analysis.inputs import RandomState, check_integer, seed_sequence

T = TypeVar("T")
R = TypeVar("R")

#: The variables that set the thread pools of OpenBLAS, MKL and OpenMP when a process starts.
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def default_jobs() -> int:
    """Number of CPU cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def share_cores(n_processes: int) -> int:
    """Give this process's BLAS and OpenMP thread pools its share of the cores.

    Every worker of a local pool calls it: each process's BLAS would otherwise start a
    thread per core, and the idle threads of one spin on the cores the others compute on
    (measured: the fit, decision and calibration tests on 2 cores in 2 processes took
    8-11 % longer). It also sets
    :data:`THREAD_VARIABLES`, so processes this one starts get the same share.

    Parameters
    ----------
    n_processes : int
        How many processes run side by side on this machine's cores.

    Returns
    -------
    int
        The threads each pool may now use: the cores (:func:`default_jobs`) divided by
        ``n_processes``, at least 1.

    Examples
    --------
    >>> import multiprocessing
    >>> with multiprocessing.get_context("fork").Pool(1) as pool:
    ...     pool.apply(share_cores, (default_jobs(),))
    1
    """
    from threadpoolctl import threadpool_limits

    n_processes = check_integer(n_processes, "share_cores: n_processes", minimum=1)
    threads = max(1, default_jobs() // n_processes)
    for name in THREAD_VARIABLES:
        os.environ[name] = str(threads)
    threadpool_limits(threads)
    return threads


def spawn_seeds(random_state: RandomState, n: int) -> list[np.random.SeedSequence]:
    """Return ``n`` independent seed sequences derived from ``random_state``.

    Parameters
    ----------
    random_state : int, numpy.random.Generator, SeedSequence or None
        The root, converted by :func:`papa_analysis.inputs.seed_sequence`: an int or a
        SeedSequence always gives the same children; a Generator is advanced by one draw,
        which seeds the root; ``None`` draws fresh entropy (not reproducible).
    n : int
        How many child streams.

    Returns
    -------
    list of numpy.random.SeedSequence
        Child ``i`` depends only on ``random_state`` and ``i``.

    Examples
    --------
    >>> a, b = spawn_seeds(1, 2)
    >>> bool(np.random.default_rng(a).integers(10**6) != np.random.default_rng(b).integers(10**6))
    True
    """
    n = check_integer(n, "spawn_seeds: n", minimum=0)
    return seed_sequence(random_state).spawn(n)


def parallel_map(
    func: Callable[[T], R],
    items: Iterable[T],
    *,
    jobs: int | None = 1,
    executor: Executor | Any | None = None,
    progress: str | None = None,
) -> list[R]:
    """Apply ``func`` to every item, in parallel, keeping input order.

    Parameters
    ----------
    func : callable
        A module-level (picklable) function of one argument.
    items : iterable
        The inputs.
    jobs : int or None, default 1
        Worker processes for the local pool: ``1`` runs in this process (no pickling,
        easiest to debug), ``None`` uses every core this process may use. Every public
        function with a ``jobs`` argument passes it here, with this default and meaning.
    executor : Executor or dask.distributed.Client, optional
        Run on this executor instead of a local pool (``jobs`` is then ignored).
    progress : str, optional
        Show a progress bar with this label (public functions take ``progress: bool`` and
        choose the label).

    Returns
    -------
    list
        ``[func(item) for item in items]``, in the order of ``items``.
    """
    work: Sequence[T] = list(items)
    results: list[Any] = [None] * len(work)
    for index, result in parallel_iter(func, work, jobs=jobs, executor=executor, progress=progress):
        results[index] = result
    return results


def parallel_iter(
    func: Callable[[T], R],
    items: Iterable[T],
    *,
    jobs: int | None = 1,
    executor: Executor | Any | None = None,
    progress: str | None = None,
) -> Iterator[tuple[int, R]]:
    """Apply ``func`` to every item; yield ``(index, result)`` as each task finishes.

    As :func:`parallel_map`, but a result is handed over as soon as it exists and is
    referenced nowhere else afterwards, so a caller that stores or writes each one and drops
    it holds only the results not yet consumed. The order of completion depends on the
    workers; ``index`` (the item's position) lets the caller put results back in order.

    Parameters
    ----------
    func, items, jobs, executor, progress
        As :func:`parallel_map`.

    Yields
    ------
    tuple of (int, object)
        The item's index in ``items`` and ``func(item)``; in input order with one job.

    Examples
    --------
    >>> sorted(parallel_iter(abs, [-3, 2], jobs=1))
    [(0, 3), (1, 2)]
    """
    work: Sequence[T] = list(items)
    n_jobs = default_jobs() if jobs is None else jobs
    if executor is None and n_jobs < 1:
        raise InputError(f"parallel_map: jobs must be >= 1, got {n_jobs}")
    bar = tqdm(total=len(work), desc=progress, disable=progress is None, leave=False)
    try:
        if executor is not None:
            yield from _completed(executor, func, work, bar)
        elif n_jobs == 1 or len(work) <= 1:
            for index, item in enumerate(work):
                result = func(item)
                bar.update()
                yield index, result
        else:
            n_workers = min(n_jobs, len(work))
            pool = ProcessPoolExecutor(
                max_workers=n_workers, initializer=share_cores, initargs=(n_workers,)
            )
            try:
                yield from _completed(pool, func, work, bar)
            finally:
                # a caller that stops early (an error, Ctrl-C) does not wait for the rest
                pool.shutdown(wait=True, cancel_futures=True)
    finally:
        bar.close()


@contextmanager
def open_executor(scheduler: str | None, *, timeout: float = 10.0) -> Iterator[Any | None]:
    """A ``dask.distributed.Client`` for a ``--scheduler`` value, closed on exit.

    Parameters
    ----------
    scheduler : str or None
        ``None``: no client (the functions then use their local process pool).
        ``"local:N"``: start a ``distributed.LocalCluster`` of ``N`` single-threaded worker
        processes on this machine, and stop it on exit. Anything else is the address of a
        running ``dask scheduler`` (``tcp://host:8786`` or ``host:8786``), whose workers must
        have papa-analysis installed.
    timeout : float
        Seconds to wait for a scheduler at an address.

    Yields
    ------
    dask.distributed.Client or None
        Pass it as ``executor=`` to any parallel function.

    Raises
    ------
    InputError
        If ``local:N`` has no positive integer ``N``, or the dask extra is not installed.
    PapaError
        If no scheduler answers at the address.

    Examples
    --------
    >>> with open_executor(None) as executor:
    ...     parallel_map(abs, [-1, 2], jobs=1, executor=executor)
    [1, 2]
    """
    if scheduler is None:
        yield None
        return
    local = re.fullmatch(r"local:(\d+)", scheduler.strip())
    if scheduler.strip().startswith("local") and (local is None or int(local.group(1)) < 1):
        raise InputError(
            f"--scheduler {scheduler!r}: expected local:N with N >= 1 worker processes, or a "
            "scheduler address such as tcp://10.0.0.5:8786"
        )
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError(
            f"--scheduler {scheduler!r} needs dask.distributed: pip install 'papa-analysis[dask]'"
        ) from None
    if local is not None:
        # one thread per process: the numba kernels and numpy loops hold the GIL
        with (
            LocalCluster(
                n_workers=int(local.group(1)),
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
            ) as cluster,
            Client(cluster) as client,
        ):
            yield client
        return
    try:
        client = Client(scheduler, timeout=timeout)
    except OSError as exc:
        raise PapaError(f"--scheduler {scheduler!r}: no dask scheduler answered ({exc})") from None
    with client:
        yield client


def _completed(
    executor: Any, func: Callable[[T], R], work: Sequence[T], bar: tqdm
) -> Iterator[tuple[int, R]]:
    """``(index, result)`` as the executor's tasks finish; each future is dropped once read."""
    if hasattr(executor, "gather"):  # a dask.distributed.Client: its futures are not stdlib ones
        from distributed import as_completed as dask_completed

        futures = executor.map(func, work, pure=False)
        index = {future.key: i for i, future in enumerate(futures)}
        finished = dask_completed(futures)
        del futures  # as_completed holds each future until it hands it over
        for future in finished:
            result = future.result()
            bar.update()
            yield index[future.key], result
            future.release()
        return
    pending = {executor.submit(func, item): i for i, item in enumerate(work)}
    for future in as_completed(pending):
        i = pending.pop(future)
        bar.update()
        yield i, future.result()
