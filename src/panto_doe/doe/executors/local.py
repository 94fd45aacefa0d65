"""Local backend: ``workers`` reusable worker processes on this machine, supervised.

Each worker process is owned by one supervisor thread of the batch (threads only wait on
pipes; the work happens in the processes). A thread takes the next run from a shared queue,
runs it in its :class:`~panto_doe.doe.executors.sandbox.Sandbox` (retrying a failed or
timed-out run up to ``retries`` times) and reports the outcome. A run that raises, crashes its
process or hangs past ``timeout_s`` therefore costs only itself (and a process restart).

Stopping (Ctrl-C, or any exception in the consumer): the stop flag is set, every worker
process is killed until its thread has ended, and no run is retried after that. The main
thread never waits without a timeout: Python runs signal handlers only in the main thread,
but the kernel may deliver a process-directed SIGINT to any thread that does not block it;
a wait on the result queue without timeout would then not notice the Ctrl-C until the next
run finished.

Unlike ``concurrent.futures.ProcessPoolExecutor`` (one dead worker breaks the pool) or joblib
(a timeout aborts the batch), nothing here is shared between workers but the queue.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Iterator, Sequence
from functools import partial

from panto_doe.doe.executors.child import Outcome
from panto_doe.doe.executors.common import Job, Task, with_retries
from panto_doe.doe.executors.sandbox import Sandbox

#: How often the consumer wakes from waiting on results (to act on a pending signal) and the
#: stopping batch kills worker processes again until their supervisor threads have ended.
_POLL_S = 0.1


class StartedWorkers:
    """Worker processes started ahead of the batch that uses them, importing ``preload``
    (fn's module) while the caller is still busy, e.g. checking its input.

    The batch takes as many as it needs (:meth:`take`); the others, and all of them when
    no batch takes them (bad input, every run cached, another backend), are killed by
    :meth:`close` or at the end of the ``with`` block.
    """

    def __init__(self, count: int, preload: tuple[str, ...] = ()) -> None:
        self._idle = [Sandbox(preload) for _ in range(count)]
        for sandbox in self._idle:
            sandbox.start()

    def take(self, count: int) -> list[Sandbox]:
        """Up to ``count`` started workers for a batch; the rest are closed."""
        taken, self._idle = self._idle[:count], self._idle[count:]
        self.close()
        return taken

    def close(self) -> None:
        """Kill the workers not taken (they may still be importing: no waiting for them)."""
        idle, self._idle = self._idle, []
        for sandbox in idle:
            sandbox.interrupt()
            sandbox.close()

    def __enter__(self) -> StartedWorkers:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def execute_local(
    job: Job, tasks: Sequence[Task], workers: int, started: StartedWorkers | None = None
) -> Iterator[tuple[int, Outcome]]:
    """Yield ``(index, outcome)`` for each task as runs complete (not in order), on the
    ``started`` workers first, then on new ones.

    Closing the generator early (error, Ctrl-C) kills the worker processes.
    """
    pending: queue.SimpleQueue[Task] = queue.SimpleQueue()
    for task in tasks:
        pending.put(task)
    results: queue.SimpleQueue[tuple[int, Outcome] | BaseException] = queue.SimpleQueue()
    stop = threading.Event()
    count = min(workers, len(tasks))
    sandboxes = started.take(count) if started is not None else []
    sandboxes += [Sandbox() for _ in range(count - len(sandboxes))]
    threads = [
        threading.Thread(target=_supervise, args=(sandbox, job, pending, results, stop))
        for sandbox in sandboxes
    ]
    for thread in threads:
        thread.start()
    try:
        for _ in range(len(tasks)):
            item = _next_result(results)
            if isinstance(item, BaseException):
                raise item
            yield item
    finally:
        stop.set()
        if _stop_workers(sandboxes, threads):
            raise KeyboardInterrupt  # a Ctrl-C that came during the stop is not lost


def _next_result(
    results: queue.SimpleQueue[tuple[int, Outcome] | BaseException],
) -> tuple[int, Outcome] | BaseException:
    """The next item of ``results``, waking every :data:`_POLL_S` (see the module docstring)."""
    while True:
        try:
            return results.get(timeout=_POLL_S)
        except queue.Empty:
            continue


def _stop_workers(sandboxes: Sequence[Sandbox], threads: Sequence[threading.Thread]) -> bool:
    """Kill the worker processes until every supervisor thread has ended.

    All workers are killed at once (not one thread after the other), and a Ctrl-C during
    this loop does not end it (it would leave threads waiting for their runs, and the
    interpreter waits for them at exit): it is only reported, by returning True.
    """
    interrupted = False
    while True:
        try:
            alive = [i for i, thread in enumerate(threads) if thread.is_alive()]
            if not alive:
                return interrupted
            for i in alive:
                sandboxes[i].interrupt()
            for i in alive:
                threads[i].join(_POLL_S / len(alive))
        except KeyboardInterrupt:
            interrupted = True


def _supervise(
    sandbox: Sandbox,
    job: Job,
    pending: queue.SimpleQueue[Task],
    results: queue.SimpleQueue[tuple[int, Outcome] | BaseException],
    stop: threading.Event,
) -> None:
    """Body of one supervisor thread: run tasks from ``pending`` until it is empty."""
    try:
        while not stop.is_set():
            try:
                index, inputs = pending.get_nowait()
            except queue.Empty:
                break
            outcome = with_retries(partial(sandbox.call, job, inputs), job.retries, stop.is_set)
            if not stop.is_set():
                results.put((index, outcome))
    except BaseException as exc:
        results.put(exc)
    finally:
        sandbox.close()
