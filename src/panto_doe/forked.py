"""Independent pieces of a stage's work (the analysis of each response) in forked processes.

A forked child starts with the parent's memory: the modules the parent imported (matplotlib,
statsmodels, …) cost it nothing, unlike a fresh worker process, which would import them
again, and the function and its items are not pickled (only the results are).
An exception raised in a child is raised again in the parent; a child that dies raises
RuntimeError. Where ``fork`` is not offered (Windows), or with one item or one worker, the
items run here, one after the other: the results are the same, only the wall time differs.

The parent's objects are frozen for the fork (:func:`gc.freeze`): a child's garbage
collections then skip the inherited objects instead of walking, and thereby copying, the
whole inherited heap (``python benchmarks/bench_analysis.py``: the CPU of the analysis
forked and one after the other).

Fork only where the parent runs no other threads (a thread holding a lock at the fork would
leave the child's copy of that lock held forever): callers use it between stages, after the
runner's threads have ended.
"""

from __future__ import annotations

import gc
import multiprocessing
import signal
import sys
import traceback
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection, wait
from typing import Any, TypeVar

Item = TypeVar("Item")
Result = TypeVar("Result")


def map_forked(fn: Callable[[Item], Result], items: Sequence[Item], workers: int) -> list[Result]:
    """``[fn(item) for item in items]``, on up to ``workers`` forked processes.

    Parameters
    ----------
    fn : callable
        Called once per item; need not be picklable (the children are forks), but its
        results must be.
    items : sequence
        The independent pieces of work; child ``k`` of ``n`` takes items ``k, k + n, …``.
    workers : int
        Most processes at a time (≥ 1): the stage's share of the machine.

    Returns
    -------
    list
        The results, in the order of ``items``.
    """
    processes = min(workers, len(items))
    if processes <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        return [fn(item) for item in items]
    context = multiprocessing.get_context("fork")
    for stream in (sys.stdout, sys.stderr):
        stream.flush()  # a child flushes its copy of the buffers at exit: no double output
    children, readers = [], []
    try:  # an interruption while forking also ends the children started so far
        gc.freeze()  # the children's collections skip the parent's objects (see the docstring)
        try:
            for k in range(processes):
                reader, writer = context.Pipe(duplex=False)
                indices = range(k, len(items), processes)
                args = (fn, items, indices, writer)
                child = context.Process(target=_serve, args=args, daemon=True)
                child.start()
                writer.close()
                children.append(child)
                readers.append(reader)
        finally:
            gc.unfreeze()
        return _collect(children, readers, len(items))
    finally:
        for child in children:
            if child.is_alive():
                child.terminate()
            child.join()


def _serve(fn: Callable[[Any], Any], items: Sequence[Any], indices: range, out: Connection) -> None:
    """Body of a child: send ``(index, True, result)`` or ``(index, False, exception)``.

    Ctrl-C is the parent's to handle (it kills the children): a child ignores it, so that
    it prints no traceback of its own.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for index in indices:
        try:
            out.send((index, True, fn(items[index])))
        except Exception as exc:  # raised again in the parent
            try:
                out.send((index, False, exc))
            except Exception:  # an exception that cannot be pickled: its traceback text
                out.send((index, False, RuntimeError("".join(traceback.format_exception(exc)))))
            return
    out.close()


def _collect(
    children: list[multiprocessing.process.BaseProcess], readers: list[Connection], n_items: int
) -> list[Any]:
    """The children's results in item order; the first exception of a child raised here."""
    results: dict[int, Any] = {}
    open_readers = {reader: child for reader, child in zip(readers, children, strict=True)}
    while len(results) < n_items:
        for reader in wait(list(open_readers)):
            try:
                index, ok, value = reader.recv()  # type: ignore[union-attr]
            except EOFError:
                child = open_readers.pop(reader)  # type: ignore[arg-type]
                child.join()
                if len(results) < n_items and child.exitcode != 0:
                    died = f"a forked child died (exit code {child.exitcode})"
                    raise RuntimeError(died) from None
                continue
            if not ok:
                raise value
            results[index] = value
        if not open_readers and len(results) < n_items:
            raise RuntimeError("the forked children ended before every item was done")
    return [results[index] for index in range(n_items)]
