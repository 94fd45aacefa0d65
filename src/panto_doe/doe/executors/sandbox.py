"""A reusable worker process that runs one fn call at a time and survives nothing it shouldn't.

The parent side of :mod:`panto_doe.doe.executors.child`. A :class:`Sandbox` starts its child
lazily, reuses it for run after run (so process start and the imports of fn's module are paid
once per worker, not once per run), and replaces it only after it died or was killed:

- fn raises → the child reports a failed outcome and stays alive;
- the child dies during a run (``os._exit``, segfault, OOM kill) → end-of-file on the
  connection → failed outcome naming the exit code or signal; a new child serves the next run;
- the run exceeds ``timeout_s`` → the child's whole process group is killed (SIGKILL, so
  grandchildren of fn go too) → timeout outcome.

Children run in their own session (Ctrl-C in a terminal reaches only the batch, which then
kills them), with single-threaded BLAS, the parent's ``sys.path`` as ``PYTHONPATH``, stdin
closed and stdout/stderr inherited. A child whose parent dies (``kill -9`` of the batch)
exits within a fraction of a second (see ``child._exit_when_orphaned``).

POSIX only (Linux, macOS): it relies on sessions, process groups and fd passing.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import time
from typing import Any

from panto_doe.doe.executors import child
from panto_doe.doe.executors.child import Outcome
from panto_doe.doe.executors.common import Job, WorkerSetupError

#: Time a worker may take to unpickle fn (i.e. import its module, e.g. exudyn ≈ 0.5 s) and
#: collect versions before it is declared broken. Generous: a loaded shared machine is slow.
LOAD_TIMEOUT_S = 120.0

#: Environment forcing single-threaded BLAS/OpenMP in workers: n workers on n cores must not
#: each start n BLAS threads.
SINGLE_THREADED_BLAS = {
    name: "1"
    for name in (
        "OMP_NUM_THREADS",
        "OPENBLAS_NUM_THREADS",
        "MKL_NUM_THREADS",
        "VECLIB_MAXIMUM_THREADS",
        "NUMEXPR_NUM_THREADS",
    )
}

#: How often a waiting supervisor checks that its worker process is still alive.
_LIVENESS_POLL_S = 0.5

_TIMED_OUT = object()
_DIED = object()


def worker_environment() -> dict[str, str]:
    """Environment of a worker process: ours, single-threaded BLAS, our ``sys.path``."""
    env = dict(os.environ)
    env.update(SINGLE_THREADED_BLAS)
    env["PYTHONPATH"] = os.pathsep.join(entry or os.getcwd() for entry in sys.path)
    return env


def describe_exit(returncode: int | None) -> str:
    """'exit code 3' or 'killed by signal SIGSEGV' for a ``Popen.returncode``."""
    if returncode is None:
        return "exit status unknown"
    if returncode < 0:
        try:
            return f"killed by signal {signal.Signals(-returncode).name}"
        except ValueError:
            return f"killed by signal {-returncode}"
    return f"exit code {returncode}"


class Sandbox:
    """One worker process, started on first use (or by :meth:`start`) and replaced after a
    crash or timeout; ``preload`` names modules it imports as it starts (fn's module)."""

    def __init__(self, preload: tuple[str, ...] = ()) -> None:
        self._proc: subprocess.Popen[bytes] | None = None
        self._conn: Any = None
        self._preload = preload

    def start(self) -> None:
        """Start the worker process now, ahead of its first run (no-op when it runs)."""
        if self._proc is None:
            self._spawn()

    def call(self, job: Job, inputs: dict[str, Any]) -> Outcome:
        """Run ``job.fn(inputs)`` in the worker process and return its outcome.

        Raises
        ------
        WorkerSetupError
            If the worker cannot load ``job.fn`` or ``job.versions``.
        """
        host, versions = self._begin(job, inputs)
        start_s = time.perf_counter()
        reply = self._wait(job.timeout_s)
        elapsed_s = time.perf_counter() - start_s
        if reply is _TIMED_OUT:
            self._kill()
            error = f"run exceeded timeout_s={job.timeout_s:g}; its worker process was killed"
            return Outcome("timeout", {}, error, elapsed_s, host, versions)
        if reply is _DIED:
            error = f"worker process died during the run ({self._reap()})"
            return Outcome("failed", {}, error, elapsed_s, host, versions)
        return Outcome(**reply[1])

    def interrupt(self) -> None:
        """Kill the current worker process from another thread (the caller of call() sees
        a died outcome and should then stop)."""
        proc = self._proc  # read once: the owning thread may replace it meanwhile
        if proc is not None:
            _kill_group(proc.pid)

    def close(self) -> None:
        """Let the worker process exit (closing its connection) and reap it."""
        if self._proc is None:
            return
        self._conn.close()
        try:
            self._proc.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            self._kill()
        self._proc = None

    def _begin(self, job: Job, inputs: dict[str, Any]) -> tuple[str, dict[str, str]]:
        """Send the request; return (host, versions) once the worker has started fn.

        A worker found dead at this point (died while idle) is replaced once.
        """
        cause = ""
        for _ in range(2):
            if self._proc is None:
                self._spawn()
            try:
                self._conn.send(("run", job.fn_pickle, inputs, job.versions_pickle))
            except OSError:
                cause = self._reap()
                continue
            reply = self._wait(LOAD_TIMEOUT_S)
            if reply is _TIMED_OUT:
                self._kill()
                raise WorkerSetupError(f"worker took more than {LOAD_TIMEOUT_S:g} s to load fn")
            if reply is _DIED:
                cause = self._reap()
                continue
            if reply[0] == "load_error":
                raise WorkerSetupError(f"worker process could not load fn:\n{reply[1]}")
            return reply[1], reply[2]
        raise WorkerSetupError(f"worker process died before starting the run ({cause})")

    def _spawn(self) -> None:
        parent_conn, child_conn = multiprocessing.Pipe(duplex=True)
        fd = child_conn.fileno()
        self._proc = subprocess.Popen(
            [sys.executable, child.__file__, str(fd), *self._preload],
            pass_fds=(fd,),
            env=worker_environment(),
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )
        child_conn.close()
        self._conn = parent_conn

    def _wait(self, timeout_s: float | None) -> object:
        """The worker's next message, or _TIMED_OUT after ``timeout_s``, or _DIED.

        Death shows as end-of-file on the connection, unless a descendant of fn inherited the
        connection and keeps it open: hence the worker process is also polled every
        :data:`_LIVENESS_POLL_S`.
        """
        deadline_s = None if timeout_s is None else time.monotonic() + timeout_s
        try:
            while True:
                remaining_s = _LIVENESS_POLL_S
                if deadline_s is not None:
                    remaining_s = min(remaining_s, max(0.0, deadline_s - time.monotonic()))
                if self._conn.poll(remaining_s):
                    return self._conn.recv()
                if self._proc is None or self._proc.poll() is not None:
                    return self._conn.recv() if self._conn.poll(0) else _DIED
                if deadline_s is not None and time.monotonic() >= deadline_s:
                    return _TIMED_OUT
        except (EOFError, OSError):
            return _DIED

    def _reap(self) -> str:
        """Collect a worker process that closed its connection; describe how it ended."""
        assert self._proc is not None
        _kill_group(self._proc.pid)  # leftovers of fn; the leader is a zombie until waited
        returncode = self._proc.wait()
        self._conn.close()
        self._proc = None
        return describe_exit(returncode)

    def _kill(self) -> None:
        assert self._proc is not None
        _kill_group(self._proc.pid)
        self._reap()


def _kill_group(pid: int) -> None:
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
