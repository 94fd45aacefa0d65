"""Run a batch of design points through any function of a parameter dict.

``run_batch(fn, runs)`` calls ``fn(inputs) -> {response: float}`` once per run and returns
one table row per run. It knows nothing of the model: any picklable module-level function
works (``panto_doe.model.evaluate`` or the user's own simulator).

Backends
--------
``"local"`` (default)
    ``workers`` reusable worker processes on this machine (:mod:`.executors.local`): a run
    that raises, kills its interpreter or hangs past ``timeout_s`` is recorded and costs only
    itself; processes are restarted only after a crash or timeout.
``"serial"``
    In the calling process, for debugging (:mod:`.executors.serial`): same records, no
    isolation, ``timeout_s`` not enforced, fn need not be picklable.
``"dask"``
    Dask distributed (:mod:`.executors.dask_backend`: local cluster, scheduler address,
    ``Client`` or e.g. a dask-jobqueue ``SLURMCluster``), with the same per-run isolation and
    timeout, and Dask's retries.

Cache and resume
----------------
With ``cache_dir``, each finished run is written there at once (:mod:`.cache`, key =
sha256 of its canonical inputs + ``cache_salt``). Calling ``run_batch`` again with the same
runs — after a crash, ``kill -9`` or Ctrl-C — executes only runs without an entry. Failed
and timed-out runs are cached too and reported as they were (a deterministic simulation
fails the same way again); pass ``retry_failed=True`` to run them again, e.g. after fixing fn
or raising ``timeout_s``. Runs with identical inputs share one entry and are executed once.

Reproducibility
---------------
The table does not depend on the backend, the number of workers or the completion order:
rows follow ``run_ids``; only ``wall_time_s`` and ``host`` describe the execution.
"""

from __future__ import annotations

import math
import numbers
import os
import pickle
import warnings
from collections.abc import Callable, Hashable, Iterator, Mapping, Sequence
from contextlib import closing
from typing import TYPE_CHECKING, Any

import pandas as pd

from panto_doe.doe.cache import ResultCache, cache_key, canonical
from panto_doe.doe.executors.child import Outcome, VersionsSpec
from panto_doe.doe.executors.common import Job, Task, WorkerSetupError
from panto_doe.doe.progress import BatchProgress, progress_lines_wanted, progress_wanted
from panto_doe.doe.records import RECORD_COLUMNS, RUN_ID_COLUMN, build_table, flatten_inputs
from panto_doe.errors import InputError

if TYPE_CHECKING:  # annotations only: the local executor is imported when it is used
    from panto_doe.doe.executors.local import StartedWorkers

BACKENDS = ("local", "serial", "dask")

Fn = Callable[[dict[str, Any]], Mapping[str, Any]]


def run_batch(
    fn: Fn,
    runs: Sequence[Mapping[str, Any]],
    *,
    run_ids: Sequence[Hashable] | None = None,
    backend: str = "local",
    workers: int | None = None,
    timeout_s: float | None = None,
    retries: int = 0,
    cache_dir: str | os.PathLike[str] | None = None,
    cache_salt: Any = "",
    retry_failed: bool = False,
    scheduler: object = None,
    versions: Sequence[str] | Callable[[], Mapping[str, str]] = (),
    progress: bool = True,
    started: StartedWorkers | None = None,
) -> pd.DataFrame:
    """Run ``fn`` on every design point and tabulate inputs, responses and run records.

    Parameters
    ----------
    fn : callable
        ``fn(inputs: dict) -> dict`` of float responses (nested dicts become dotted names).
        For the process backends it must be a module-level function importable by worker
        processes (they get this process's ``sys.path``).
    runs : sequence of mappings
        One inputs dict per run (nested dicts allowed; flattened to dotted columns).
        A DataFrame of design points can be passed as ``df.to_dict("records")``.
    run_ids : sequence, optional
        Unique id of each run (default ``0 .. len(runs) - 1``); the table's row order.
    backend : {"local", "serial", "dask"}
        Where runs execute (see module docstring).
    workers : int, optional
        Concurrent worker processes (default ``os.cpu_count()``); for ``"dask"`` only used
        when no ``scheduler`` is given.
    timeout_s : float, optional
        Wall-time limit per fn call; the worker process is killed and the run recorded as
        ``timeout``. Loading fn's module in a fresh worker does not count.
    retries : int
        Extra attempts for a run that failed or timed out, within this batch.
    cache_dir : path, optional
        Cache folder for results and resume (see module docstring).
    cache_salt : JSON value
        Everything the result depends on besides the inputs (model version, solver
        settings ...); part of the cache key.
    retry_failed : bool
        Run cached failed/timed-out runs again instead of reporting the cached outcome.
    scheduler : None, str, distributed.Client or cluster
        Dask only: where to run (None → a LocalCluster of ``workers`` processes).
    versions : sequence of str or callable
        Extra version information for the ``versions`` column, gathered in the worker:
        distribution names (e.g. ``("exudyn",)``) or a module-level callable returning
        ``{name: version}``. python and numpy are always recorded.
    progress : bool
        Show a progress bar with ETA on a terminal, plain progress lines on a redirected
        stderr (:mod:`panto_doe.doe.progress`; nothing under CI).
    started : StartedWorkers, optional
        ``"local"`` only: worker processes the caller started ahead of the batch
        (:func:`start_workers`), used before new ones; closed when the batch ends, used
        or not.

    Returns
    -------
    pandas.DataFrame
        One row per run, in ``run_ids`` order: ``run_id``, inputs, responses, ``status``
        (``ok`` | ``failed`` | ``timeout``), ``error`` (traceback tail or cause, empty when
        ok), ``wall_time_s`` (of the fn call), ``host``, ``versions`` (JSON text).

    Raises
    ------
    InputError
        For invalid arguments, an fn worker processes cannot import, or inputs that cannot
        be cached.
    """
    try:
        runs = _check_runs(runs)
        run_ids = _check_run_ids(run_ids, len(runs))
        workers = _check_options(backend, workers, timeout_s, retries, scheduler)
        versions = _check_versions(versions)
        outcomes: list[Outcome | None] = [None] * len(runs)
        cache = ResultCache(cache_dir) if cache_dir is not None else None
        keys = _cache_keys(runs, cache_salt) if cache is not None else []
        if cache is not None:
            for index, key in enumerate(keys):
                hit = cache.load(key)
                if hit is not None and (hit.status == "ok" or not retry_failed):
                    outcomes[index] = hit
        groups = _group_pending(outcomes, keys)
        tasks: list[Task] = [(index, runs[index]) for index in groups]
        n_cached = sum(outcome is not None for outcome in outcomes)
        finished = _execute(
            fn, tasks, backend, workers, timeout_s, retries, scheduler, versions, started
        )
        bar = BatchProgress(
            len(tasks), n_cached, progress_wanted(progress), progress_lines_wanted(progress)
        )
        with bar, closing(finished):
            for index, outcome in finished:
                if cache is not None:
                    cache.store(keys[index], runs[index], cache_salt, outcome)
                for member in groups[index]:
                    outcomes[member] = outcome
                bar.advance(outcome)
        done = [outcome for outcome in outcomes if outcome is not None]
        assert len(done) == len(runs), "a backend lost runs"
        return build_table(run_ids, runs, done)
    finally:
        if started is not None:
            started.close()


def start_workers(workers: int, preload: Sequence[str] = ()) -> StartedWorkers:
    """Start ``workers`` local worker processes now, each importing the modules ``preload``
    (fn's module), for a later :func:`run_batch` (``started=``); use it as a ``with``
    block so that workers no batch takes are killed."""
    # deferred: only the local backend's executor is imported
    from panto_doe.doe.executors.local import StartedWorkers

    return StartedWorkers(workers, tuple(preload))


def _execute(
    fn: Fn,
    tasks: list[Task],
    backend: str,
    workers: int,
    timeout_s: float | None,
    retries: int,
    scheduler: object,
    versions: VersionsSpec,
    started: StartedWorkers | None = None,
) -> Iterator[tuple[int, Outcome]]:
    """Outcomes from the chosen backend, as runs complete; setup errors become InputError."""
    if not tasks:
        return
    try:
        if backend == "serial":
            # deferred: only the chosen backend's executor is imported (dask is optional)
            from panto_doe.doe.executors.serial import execute_serial

            yield from execute_serial(fn, versions, retries, tasks)
            return
        job = Job(_pickled("fn", fn), _pickled("versions", versions), timeout_s, retries)
        if backend == "local":
            # deferred: only the chosen backend's executor is imported
            from panto_doe.doe.executors.local import execute_local

            yield from execute_local(job, tasks, workers, started)
        else:
            # deferred: only the chosen backend's executor is imported (dask is optional)
            from panto_doe.doe.executors.dask_backend import execute_dask

            yield from execute_dask(job, tasks, workers, scheduler)
    except WorkerSetupError as exc:
        raise InputError(str(exc), field="fn", value=_name(fn)) from exc


def _pickled(field: str, value: object) -> bytes:
    """``pickle.dumps(value)`` for worker processes, or an InputError saying why not."""
    if getattr(value, "__module__", None) == "__main__":
        raise InputError(
            "is defined in __main__ (a script or notebook), which worker processes cannot "
            "import; move it to a module, or use backend='serial'",
            field=field,
            value=_name(value),
        )
    try:
        return pickle.dumps(value)
    except (pickle.PicklingError, TypeError, AttributeError) as exc:
        raise InputError(
            f"must be picklable for worker processes ({exc}); use a module-level function "
            "(not a lambda, local function or bound method of an unpicklable object), "
            "or backend='serial'",
            field=field,
            value=_name(value),
        ) from exc


def _name(value: object) -> str:
    module = getattr(value, "__module__", None)
    qualname = getattr(value, "__qualname__", None)
    return f"{module}.{qualname}" if module and qualname else repr(value)


def _check_runs(runs: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    if isinstance(runs, Mapping | str) or not isinstance(runs, Sequence):
        raise InputError(
            "must be a sequence of inputs dicts",
            field="runs",
            value=type(runs).__name__,
            allowed="list of dicts (for a DataFrame: df.to_dict('records'))",
        )
    checked = []
    for position, point in enumerate(runs):
        if not isinstance(point, Mapping):
            raise InputError(
                "each run must be a dict of inputs",
                field=f"runs[{position}]",
                value=point,
                allowed="dict",
            )
        clashes = sorted({RUN_ID_COLUMN, *RECORD_COLUMNS}.intersection(flatten_inputs(point)))
        if clashes:
            raise InputError(
                "input names clash with columns the runner adds",
                field=f"runs[{position}]",
                value=clashes,
                allowed=f"any name but {[RUN_ID_COLUMN, *RECORD_COLUMNS]}",
            )
        checked.append(dict(point))
    return checked


def _check_run_ids(run_ids: Sequence[Hashable] | None, n_runs: int) -> list[Hashable]:
    if run_ids is None:
        return list(range(n_runs))
    ids = list(run_ids)
    if len(ids) != n_runs:
        raise InputError(
            f"has {len(ids)} ids for {n_runs} runs", field="run_ids", allowed="one id per run"
        )
    seen: set[Hashable] = set()
    duplicates = [run_id for run_id in ids if run_id in seen or seen.add(run_id)]
    if duplicates:
        raise InputError("ids must be unique", field="run_ids", value=duplicates[:5])
    return ids


def _check_options(
    backend: str, workers: int | None, timeout_s: float | None, retries: int, scheduler: object
) -> int:
    """Validate the execution options; return the number of workers."""
    if backend not in BACKENDS:
        raise InputError("unknown backend", field="backend", value=backend, allowed=str(BACKENDS))
    if workers is None:
        workers = os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
        raise InputError("invalid", field="workers", value=workers, allowed="integer >= 1")
    if timeout_s is not None and not (
        isinstance(timeout_s, numbers.Real) and math.isfinite(timeout_s) and timeout_s > 0
    ):
        raise InputError("invalid", field="timeout_s", value=timeout_s, allowed="None or > 0")
    if isinstance(retries, bool) or not isinstance(retries, numbers.Integral) or retries < 0:
        raise InputError("invalid", field="retries", value=retries, allowed="integer >= 0")
    if scheduler is not None and backend != "dask":
        raise InputError(
            "is only used by the dask backend",
            field="scheduler",
            value=scheduler,
            allowed="None unless backend='dask'",
        )
    if timeout_s is not None and backend == "serial":
        warnings.warn("backend='serial' does not enforce timeout_s", stacklevel=3)
    return int(workers)


def _check_versions(versions: Sequence[str] | Callable[[], Mapping[str, str]]) -> VersionsSpec:
    if callable(versions):
        return versions
    names = (versions,) if isinstance(versions, str) else tuple(versions)
    if not all(isinstance(name, str) for name in names):
        raise InputError(
            "invalid",
            field="versions",
            value=versions,
            allowed="distribution names or a callable returning {name: version}",
        )
    return names


def _cache_keys(runs: list[dict[str, Any]], salt: Any) -> list[str]:
    try:
        canonical(salt)
    except TypeError as exc:
        raise InputError(str(exc), field="cache_salt", allowed="JSON data") from exc
    keys = []
    for position, point in enumerate(runs):
        try:
            keys.append(cache_key(point, salt))
        except TypeError as exc:
            raise InputError(
                f"cannot be cached: {exc}",
                field=f"runs[{position}]",
                allowed="JSON data: str, bool, int, finite float, None, lists, str-keyed dicts",
            ) from exc
    return keys


def _group_pending(outcomes: list[Outcome | None], keys: list[str]) -> dict[int, list[int]]:
    """Runs to execute: first index → all indices that take its outcome.

    With a cache, runs with the same key are executed once; without, every run is.
    """
    groups: dict[int, list[int]] = {}
    first_of_key: dict[str, int] = {}
    for index, outcome in enumerate(outcomes):
        if outcome is not None:
            continue
        if not keys:
            groups[index] = [index]
            continue
        first = first_of_key.setdefault(keys[index], index)
        groups.setdefault(first, []).append(index)
    return groups


__all__ = ["BACKENDS", "run_batch", "start_workers"]
