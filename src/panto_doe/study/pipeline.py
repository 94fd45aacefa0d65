"""The study pipeline: validate → design → runs → analysis → report.

Each stage writes its artefact to the results folder, so any stage can be rerun from the one
before: ``design.csv`` / ``design_coded.csv`` and ``study.lock.yaml`` (design), ``cache/``
(one file per finished run, written by the runner as each run completes) and ``runs.csv``
(runs), ``timeseries/<run_id>.csv`` (the runs of ``keep_timeseries``, simulated again),
``effects.csv``, ``anova.csv``, … (analysis of the first response in the folder
itself, of the other responses in ``analysis/<response>/``), ``figures/`` and
``report.html`` (report). The functions here carry the names of the ``panto-doe`` commands.
``run`` and ``design`` hold the folder while they write it (``panto-doe.owner.json``,
:mod:`.owner`) and refuse a folder of another study unless ``force`` (:mod:`.output_files`).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib
import os
import sys
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd
import yaml

import panto_doe
from panto_doe.errors import InputError
from panto_doe.io import output_folder, write_table
from panto_doe.results_folder import (
    CACHE_DIR,
    DESIGN_CODED_FILE,
    DESIGN_FILE,
    LOCK_FILE,
    RUNS_FILE,
)
from panto_doe.study.analysis import analyse, analyses_of
from panto_doe.study.binding import DesignTable, design_table, run_inputs
from panto_doe.study.criteria import write_criteria
from panto_doe.study.loading import LoadedStudy, load_parameters, load_study
from panto_doe.study.lock import lock_document, step_warning, write_lock
from panto_doe.study.output_files import clear_study_files
from panto_doe.study.owner import own_folder
from panto_doe.study.timeseries import check_kept_runs, keep_timeseries

if TYPE_CHECKING:  # annotations only: the runner is imported when the runs start
    from panto_doe.doe.executors.local import StartedWorkers

#: Columns of the runner's record that the run table keeps.
RECORD_COLUMNS = ("status", "error", "wall_time_s", "host")

#: What a worker imports to run :func:`_evaluate`'s function (exudyn, scipy, the model), as
#: it starts: workers started with the command import it while this process
#: still reads and checks the study.
WORKER_PRELOAD = ("panto_doe.model.evaluate",)

#: What the report (matplotlib) and the analysis (statsmodels, scipy.stats) import:
#: imported while the runs execute, when this process only waits for results; the
#: analysis only for a study that has analyses.
REPORT_MODULES = ("panto_doe.report.html",)
ANALYSIS_MODULES = ("panto_doe.doe.analysis",)


@dataclass(frozen=True)
class RunSummary:
    """What ``panto-doe run`` did.

    Attributes
    ----------
    out_dir : Path
        The results folder.
    n_runs : int
        Runs in the study.
    failed : list of str
        Ids of runs that failed or timed out.
    report : Path
        The report written.
    failed_cached : list of str
        Those of ``failed`` reported from the cache of an earlier run (not run again).
    """

    out_dir: Path
    n_runs: int
    failed: list[str] = field(default_factory=list)
    report: Path | None = None
    failed_cached: list[str] = field(default_factory=list)


def validate(
    study_file: str | Path,
    *,
    parameter_set: str | None = None,
    overrides: dict[str, float] | None = None,
) -> tuple[LoadedStudy, DesignTable]:
    """Check a study file and build its design (no runs).

    ``parameter_set`` and ``overrides`` (``--param-set``, ``--set``) change the study's
    ``model`` block without editing the file; they are checked like the file's own.

    Raises
    ------
    InputError
        Anything wrong with the file, with file, line, field, value and what is allowed.
    """
    loaded = load_study(study_file, parameter_set=parameter_set, overrides=overrides)
    table = design_table(loaded)
    check_kept_runs(loaded, table)
    return loaded, table


def design(
    study_file: str | Path,
    out: str | Path | None = None,
    *,
    wait: bool = False,
    force: bool = False,
    parameter_set: str | None = None,
    overrides: dict[str, float] | None = None,
    announce: Callable[[LoadedStudy, DesignTable], None] | None = None,
) -> Path:
    """Write ``design.csv`` (natural units), ``design_coded.csv`` and ``study.lock.yaml``.

    Returns the results folder. ``wait``, ``force``, ``parameter_set`` and ``overrides`` as
    for :func:`run`; ``announce(loaded, table)`` (the CLI's printout of the design) is
    called once the folder is held, so a busy folder is refused before anything is shown.
    """
    loaded, table = validate(study_file, parameter_set=parameter_set, overrides=overrides)
    out_dir = loaded.output_dir(out)
    with _own_for_study(loaded, out_dir, wait=wait, force=force):
        if announce is not None:
            announce(loaded, table)
        _write_design(loaded, table, out_dir)
    return out_dir


@contextlib.contextmanager
def _own_for_study(
    loaded: LoadedStudy, out_dir: Path, *, wait: bool, force: bool
) -> Iterator[None]:
    """Hold ``out_dir`` (owner file) and make sure it is this study's folder.

    A folder whose ``study.lock.yaml`` names another study is refused, or with ``force``
    cleared of that study's files (only files panto-doe writes).
    """
    output_folder(out_dir, "--out or the study's output")
    with own_folder(out_dir, study=loaded.study.name, wait=wait):
        previous = _previous_study(out_dir)
        if previous is not None and previous != repr(loaded.study.name):
            if not force:
                raise InputError(
                    f"holds the results of another study ({previous}; see its {LOCK_FILE}); "
                    f"choose another --out, or add --force to delete that study's files "
                    "(only files panto-doe writes) and run this one there",
                    file=str(out_dir),
                    allowed=f"a new folder or one of study {loaded.study.name!r}",
                )
            cleared = clear_study_files(out_dir)
            print(
                f"panto-doe: --force: deleted {len(cleared.removed)} file(s) of study "
                f"{previous} from {out_dir}"
                + (
                    f"; kept {len(cleared.kept)} that panto-doe did not write: "
                    + ", ".join(str(p.relative_to(out_dir)) for p in cleared.kept[:10])
                    + (" …" if len(cleared.kept) > 10 else "")
                    if cleared.kept
                    else ""
                ),
                file=sys.stderr,
            )
        yield


def _previous_study(out_dir: Path) -> str | None:
    """The quoted name of the study whose ``study.lock.yaml`` is in ``out_dir`` (None: no
    lock file; 'an unreadable …' when it cannot be read, which counts as another study)."""
    path = out_dir / LOCK_FILE
    if not path.is_file():
        return None
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
        name = document["study"]["name"]
    except (OSError, UnicodeDecodeError, yaml.YAMLError, KeyError, TypeError):
        return "an unreadable study.lock.yaml"
    return repr(name) if isinstance(name, str) else "an unreadable study.lock.yaml"


def _write_design(loaded: LoadedStudy, table: DesignTable, out_dir: Path) -> None:
    write_lock(out_dir, lock_document(loaded, table))
    write_table(out_dir / DESIGN_FILE, table.natural)
    if table.coded is not None:
        write_table(out_dir / DESIGN_CODED_FILE, table.coded)


def cache_salt(parameters: Any) -> str:
    """Salt of the run cache: the package version, the model's source code, the verified
    step table (a run without a step takes its default from it) and the values of the
    parameter set the runs are evaluated with.

    The runner keys each run by a hash of its inputs (set name, overrides, run conditions)
    and this salt. The inputs name the parameter set but do not hold its values, so their
    hash is here; the model code stays in the key too, since a result is a function of the
    code as much as of the values: a changed force law in a checkout (same version) must not
    return the old runs.
    """
    digest = hashlib.sha256(panto_doe.__version__.encode())
    model_dir = Path(panto_doe.__file__).parent / "model"
    for source in sorted(model_dir.rglob("*.py")):
        digest.update(source.relative_to(model_dir).as_posix().encode())
        digest.update(source.read_bytes())
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.time_steps import step_table

    digest.update(repr(step_table()).encode())
    digest.update(repr(sorted(parameters.to_dict().items())).encode())
    return digest.hexdigest()


def run_table(table: DesignTable, batch: pd.DataFrame) -> pd.DataFrame:
    """The tidy run table: design columns, then responses, then status columns.

    One row per run in standard order; factor columns named as in the study, responses by
    their metric names (units in the names), ``status`` (ok | failed | timeout), ``error``.
    """
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.metrics import METRIC_NAMES

    responses = [c for c in METRIC_NAMES if c in batch.columns]
    kept = batch[["run_id", *responses, *RECORD_COLUMNS]]
    merged = table.natural.merge(kept, on="run_id", how="left", validate="one_to_one")
    return merged.sort_values("std_order").reset_index(drop=True)


def _evaluate(parameters: Any) -> Callable[[dict[str, Any]], dict[str, float]]:
    """The runner's function: the model's evaluation bound to the study's parameter set,
    loaded once here instead of once per run."""
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.evaluate import evaluate_with

    return functools.partial(evaluate_with, parameters)


def execute(
    loaded: LoadedStudy,
    table: DesignTable,
    out_dir: Path,
    *,
    backend: str | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    retry_failed: bool = False,
    quiet: bool = False,
    started: StartedWorkers | None = None,
) -> tuple[pd.DataFrame, list[str]]:
    """Run every run of the design (cached runs are not run again); write ``runs.csv``.

    ``started``: worker processes started ahead (:func:`_start_workers`), used first.
    Returns the run table and the ids of runs whose failure or timeout was reported from
    the cache (none with ``retry_failed``).
    """
    # deferred: the runner and its executors are slow to import
    from panto_doe.doe.cache import ResultCache, cache_key
    from panto_doe.doe.executors import local  # noqa: F401  # before the background imports
    from panto_doe.doe.runner import run_batch

    execution = loaded.study.execution
    inputs = run_inputs(loaded, table)
    order = table.natural["run_order"].argsort().tolist()
    parameters = load_parameters(loaded.parameter_set)
    salt = cache_salt(parameters)
    cache = ResultCache(out_dir / CACHE_DIR)
    failed_cached = [
        str(table.run_ids[i])
        for i in order
        if not retry_failed
        and (hit := cache.load(cache_key(inputs[i], salt))) is not None
        and hit.status != "ok"
    ]
    with _importing(REPORT_MODULES + (ANALYSIS_MODULES if analyses_of(loaded) else ())):
        batch = run_batch(
            _evaluate(parameters),
            [inputs[i] for i in order],
            run_ids=[table.run_ids[i] for i in order],
            backend=backend or execution.backend,
            workers=workers if workers is not None else execution.workers,
            timeout_s=execution.timeout_s,
            retries=execution.retries,
            cache_dir=out_dir / CACHE_DIR,
            cache_salt=salt,
            scheduler=scheduler if scheduler is not None else execution.scheduler,
            retry_failed=retry_failed,
            versions=("exudyn", "panto_doe"),
            progress=not quiet,
            started=started,
        )
    runs = run_table(table, batch)
    write_table(out_dir / RUNS_FILE, runs)
    write_criteria(out_dir, runs)
    return runs, failed_cached


@contextlib.contextmanager
def _importing(modules: tuple[str, ...]) -> Iterator[None]:
    """Import ``modules`` on a background thread for the duration of the block.

    An import that fails here is left to the stage that needs the module, which raises it
    with its own context.
    """

    def load() -> None:
        for name in modules:
            with contextlib.suppress(ImportError):
                importlib.import_module(name)

    thread = threading.Thread(target=load, name="panto-doe-imports", daemon=True)
    thread.start()
    try:
        yield
    finally:
        thread.join()


def _start_workers(
    backend: str | None, workers: int | None
) -> contextlib.AbstractContextManager[StartedWorkers | None]:
    """Worker processes for the runs, started before the study is read (reading it takes a
    while here): as many as ``--workers`` or the cores, unless ``--backend`` is not local. The
    runs take those they need; the rest are killed (:class:`StartedWorkers`)."""
    if backend not in (None, "local"):
        return contextlib.nullcontext()
    # deferred: the runner and its executors are slow to import
    from panto_doe.doe.runner import start_workers

    return start_workers(workers or os.cpu_count() or 1, WORKER_PRELOAD)


def local_workers(loaded: LoadedStudy, backend: str | None, workers: int | None) -> int:
    """Processes of this machine a study's stages after the runs may use: the runs' workers
    (option, study, else every core), 1 for the serial backend."""
    if (backend or loaded.study.execution.backend) == "serial":
        return 1
    chosen = workers if workers is not None else loaded.study.execution.workers
    return min(chosen or os.cpu_count() or 1, os.cpu_count() or 1)


def run(
    study_file: str | Path,
    out: str | Path | None = None,
    *,
    backend: str | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    retry_failed: bool = False,
    quiet: bool = False,
    wait: bool = False,
    force: bool = False,
    parameter_set: str | None = None,
    overrides: dict[str, float] | None = None,
) -> RunSummary:
    """Design → runs → analysis → report for one study file.

    Rerunning after an interruption (even ``kill -9``) runs only the runs whose cached
    result is missing. Command-line options override the study's ``execution`` block.

    The results folder is held for the whole run (owner file, :mod:`.owner`): while another
    command holds it this raises InputError, or with ``wait`` waits for it. A folder of
    another study is refused, or with ``force`` cleared of that study's files first.

    ``parameter_set`` and ``overrides`` (``--param-set NAME|FILE``, ``--set PATH=VALUE``)
    replace the study's parameter set and add to its ``model.overrides`` without editing the
    file; they are checked before any run and recorded in ``study.lock.yaml``
    (``command_line``) and the report.
    """
    with _start_workers(backend, workers) as started:
        loaded, table = validate(study_file, parameter_set=parameter_set, overrides=overrides)
        warning = step_warning(loaded, load_parameters(loaded.parameter_set).catenary_kind)
        if warning:
            print(warning, file=sys.stderr)
        out_dir = loaded.output_dir(out)
        with _own_for_study(loaded, out_dir, wait=wait, force=force):
            _write_design(loaded, table, out_dir)
            runs, failed_cached = execute(
                loaded,
                table,
                out_dir,
                backend=backend,
                workers=workers,
                scheduler=scheduler,
                retry_failed=retry_failed,
                quiet=quiet,
                started=started,
            )
            failed = [str(run_id) for run_id in runs.loc[runs["status"] != "ok", "run_id"]]
            keep_timeseries(loaded, table, runs, out_dir)
            analyse(
                loaded,
                out_dir,
                runs,
                table,
                runs_failed=bool(failed),
                workers=local_workers(loaded, backend, workers),
            )
            # deferred: the report loads matplotlib (imported during the runs)
            from panto_doe.report import build_report

            report_path = build_report(out_dir)
    return RunSummary(out_dir, len(runs), failed, report_path, failed_cached)


def report(results_dir: str | Path) -> Path:
    """Rebuild ``report.html`` (and its figures) from a results folder alone."""
    # deferred: the report loads matplotlib
    from panto_doe.report import build_report

    return build_report(Path(results_dir))
