"""One executor for every embarrassingly parallel loop (simulation, pairwise EMD, fits).

``parallel_map`` runs a picklable function over items in local worker processes, or on any
object with the ``concurrent.futures.Executor`` interface — a ``dask.distributed.Client``
qualifies — and always returns results in input order, so the outcome never depends on the
number of workers. ``spawn_seeds`` derives independent random streams from one
``random_state``, one per task, for the same reason.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from typing import Any, TypeVar

import numpy as np
from tqdm.auto import tqdm

from papa_analysis.errors import InputError
from papa_analysis.inputs import RandomState, check_integer, seed_sequence

T = TypeVar("T")
R = TypeVar("R")


def default_jobs() -> int:
    """Number of CPU cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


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
    bar = tqdm(total=len(work), desc=progress, disable=progress is None, leave=False)
    try:
        if executor is None:
            n_jobs = default_jobs() if jobs is None else jobs
            if n_jobs < 1:
                raise InputError(f"parallel_map: jobs must be >= 1, got {n_jobs}")
            if n_jobs == 1 or len(work) <= 1:
                results = []
                for item in work:
                    results.append(func(item))
                    bar.update()
                return results
            with ProcessPoolExecutor(max_workers=min(n_jobs, len(work))) as pool:
                return _collect(pool, func, work, bar)
        return _collect(executor, func, work, bar)
    finally:
        bar.close()


def _collect(executor: Any, func: Callable[[T], R], work: Sequence[T], bar: tqdm) -> list[R]:
    if hasattr(executor, "gather"):  # a dask.distributed.Client: its futures are not stdlib ones
        results = executor.gather(executor.map(func, work, pure=False))
        bar.update(len(work))
        return list(results)
    futures = {executor.submit(func, item): i for i, item in enumerate(work)}
    results: list[Any] = [None] * len(work)
    for future in as_completed(futures):
        results[futures[future]] = future.result()
        bar.update()
    return results
