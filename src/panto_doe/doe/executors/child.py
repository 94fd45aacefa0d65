"""Code that runs one design point: the execution core and the worker-process request loop.

This module is the *inside* of a worker. The serial backend calls :func:`execute` in the
caller's process; the local and Dask backends start this file as a script in a child process
(``python child.py FD [MODULE ...]``, importing the MODULEs first), which serves requests on
the inherited connection ``FD`` until the parent closes it. It therefore uses the standard
library only and no package-relative imports:
run by path it must not import ``panto_doe.doe`` (whose ``__init__`` may pull in heavy
analysis packages) — only the user's ``fn`` decides what a worker imports.

Protocol (pickled tuples over a :class:`multiprocessing.connection.Connection`)::

    parent -> child   ("run", fn_pickle, inputs, versions_pickle)
    child  -> parent  ("load_error", traceback_text)        fn or versions could not be loaded
                      ("started", host, versions)           just before fn(inputs) is called
                      ("done", outcome_fields)              fn returned or raised

A child that dies between "started" and "done" (``os._exit``, segfault, killed) is detected by
the parent as end-of-file on the connection.
"""

from __future__ import annotations

import dataclasses
import faulthandler
import importlib
import importlib.metadata
import numbers
import os
import pickle
import platform
import socket
import sys
import threading
import time
import traceback
from collections.abc import Callable, Mapping
from typing import Any

#: Longest error text kept in a record (the tail of the traceback is the informative part).
ERROR_TAIL_CHARS = 4000

#: How often an executing child checks that its parent is still alive.
_PARENT_POLL_S = 0.2

VersionsSpec = tuple[str, ...] | Callable[[], Mapping[str, str]]


@dataclasses.dataclass(frozen=True)
class Outcome:
    """Result of one attempt at one run.

    Attributes
    ----------
    status : str
        ``"ok"``, ``"failed"`` (fn raised, returned something other than a dict of numbers,
        or its process died) or ``"timeout"`` (its process was killed after ``timeout_s``).
    responses : dict of str to float
        Flattened responses (nested dicts become dotted names); empty unless ``status == "ok"``.
    error : str
        Empty when ok, else the tail of the traceback or the cause of the process death.
    wall_time_s : float
        Wall time of the ``fn(inputs)`` call, measured where it ran.
    host : str
        Host name of the machine that ran it.
    versions : dict of str to str
        Package versions in the process that ran it (python, numpy, plus the caller's extras).
    """

    status: str
    responses: dict[str, float]
    error: str
    wall_time_s: float
    host: str
    versions: dict[str, str]


def error_tail(text: str) -> str:
    """Keep the last :data:`ERROR_TAIL_CHARS` characters of an error text."""
    if len(text) <= ERROR_TAIL_CHARS:
        return text
    return "...\n" + text[-ERROR_TAIL_CHARS:]


def collect_versions(spec: VersionsSpec) -> dict[str, str]:
    """Versions of python, numpy and the caller's extras, as seen by this process.

    Parameters
    ----------
    spec : tuple of str or callable
        Extra distribution names looked up with :func:`importlib.metadata.version`, or a
        callable returning a mapping of name to version text (e.g. a model's git revision).
    """
    versions = {"python": platform.python_version()}
    names = ("numpy",) if callable(spec) else ("numpy", *spec)
    for name in names:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    if callable(spec):
        versions.update({str(key): str(value) for key, value in dict(spec()).items()})
    return versions


def flatten_responses(responses: object) -> dict[str, float]:
    """Check that fn returned a mapping of numbers; flatten nested mappings to dotted names.

    Raises
    ------
    TypeError
        If ``responses`` is not a mapping, or a leaf is not a real number.
    """
    if not isinstance(responses, Mapping):
        raise TypeError(
            f"fn must return a dict of floats, got {type(responses).__name__}: {responses!r:.200}"
        )
    flat: dict[str, float] = {}
    for key, value in responses.items():
        if isinstance(value, Mapping):
            for sub_key, sub_value in flatten_responses(value).items():
                flat[f"{key}.{sub_key}"] = sub_value
        elif isinstance(value, numbers.Real):
            flat[str(key)] = float(value)
        else:
            raise TypeError(
                f"fn must return a dict of floats; response {key!r} is "
                f"{type(value).__name__}: {value!r:.200}"
            )
    return flat


def execute(
    fn: Callable[[dict[str, Any]], Mapping[str, Any]],
    inputs: dict[str, Any],
    host: str,
    versions: dict[str, str],
) -> Outcome:
    """Call ``fn(inputs)`` once, timing it and turning an exception into a failed outcome.

    ``KeyboardInterrupt`` is not caught (Ctrl-C must stop a serial batch); ``SystemExit``
    raised by fn is recorded as a failure like any exception.
    """
    start_s = time.perf_counter()
    try:
        responses = flatten_responses(fn(inputs))
    except (Exception, SystemExit) as exc:
        error = error_tail("".join(traceback.format_exception(exc)))
        return Outcome("failed", {}, error, time.perf_counter() - start_s, host, versions)
    return Outcome("ok", responses, "", time.perf_counter() - start_s, host, versions)


def _exit_when_orphaned(parent_pid: int) -> None:
    """Kill this process soon after its parent dies (e.g. ``kill -9`` of the batch)."""
    while os.getppid() == parent_pid:
        time.sleep(_PARENT_POLL_S)
    os._exit(70)


def serve(conn: Any) -> None:
    """Answer ``run`` requests on ``conn`` until the parent closes it."""
    threading.Thread(target=_exit_when_orphaned, args=(os.getppid(),), daemon=True).start()
    host = socket.gethostname()
    functions: dict[bytes, Any] = {}
    versions: dict[bytes, dict[str, str]] = {}
    while True:
        try:
            _, fn_pickle, inputs, versions_pickle = conn.recv()
        except EOFError:
            return
        try:
            if fn_pickle not in functions:
                functions[fn_pickle] = pickle.loads(fn_pickle)
            if versions_pickle not in versions:
                versions[versions_pickle] = collect_versions(pickle.loads(versions_pickle))
        except BaseException as exc:
            conn.send(("load_error", error_tail("".join(traceback.format_exception(exc)))))
            continue
        conn.send(("started", host, versions[versions_pickle]))
        outcome = execute(functions[fn_pickle], inputs, host, versions[versions_pickle])
        conn.send(("done", dataclasses.asdict(outcome)))


def preload(modules: list[str]) -> None:
    """Import ``modules`` (fn's, named by the caller) before the first request arrives.

    A worker started ahead of its batch pays its imports while the parent is still busy;
    a module that cannot be imported is skipped here: unpickling fn raises the error, with
    its traceback, as a load error of the run.
    """
    for name in modules:
        try:
            importlib.import_module(name)
        except Exception:  # reported when fn is loaded (see the docstring)
            continue


def main(argv: list[str]) -> None:
    """Entry point of a worker process: ``python child.py FD [MODULE ...]``."""
    from multiprocessing.connection import Connection

    # Run by path, Python put this file's folder first on sys.path; drop it so that sibling
    # module names cannot shadow installed packages.
    if sys.path and os.path.dirname(os.path.abspath(__file__)) == os.path.abspath(sys.path[0]):
        del sys.path[0]
    faulthandler.enable()  # a segfaulting fn leaves a Python traceback on stderr
    preload(argv[2:])
    serve(Connection(int(argv[1])))


if __name__ == "__main__":
    main(sys.argv)
