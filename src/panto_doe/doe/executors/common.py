"""Shared by the backends: the job sent to worker processes, the retry loop, the setup error."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    # a type only: every command imports this module (the CLI catches WorkerSetupError),
    # and the worker's module (socket, pickle, threading, ...) would slow its start
    from panto_doe.doe.executors.child import Outcome

#: One run handed to a backend: its position in the batch and its inputs.
Task = tuple[int, dict[str, Any]]


class WorkerSetupError(RuntimeError):
    """A worker process could not load fn or the versions spec (e.g. module not importable).

    This is an environment problem, not a result of the run, so it aborts the batch and is
    never cached.
    """


@dataclasses.dataclass(frozen=True)
class Job:
    """What a worker process needs to run any run of a batch (sent once per run; small).

    Attributes
    ----------
    fn_pickle : bytes
        ``pickle.dumps(fn)``: a reference to a module-level function the worker imports.
    versions_pickle : bytes
        ``pickle.dumps`` of the versions spec (see ``child.collect_versions``).
    timeout_s : float or None
        Wall-time limit of one ``fn`` call; the worker process is killed when it is exceeded.
    retries : int
        Extra attempts for a run that failed or timed out.
    """

    fn_pickle: bytes
    versions_pickle: bytes
    timeout_s: float | None
    retries: int


def with_retries(
    attempt: Callable[[], Outcome], retries: int, stopped: Callable[[], bool] = lambda: False
) -> Outcome:
    """Call ``attempt`` until it returns an ok outcome or ``1 + retries`` attempts are used.

    No new attempt is made once ``stopped()`` is true: after Ctrl-C the batch kills the
    worker processes, and a run killed that way must not be started again (a retry would
    spawn a worker process, and call fn, while the batch is shutting down).
    """
    outcome = attempt()
    for _ in range(retries):
        if outcome.status == "ok" or stopped():
            break
        outcome = attempt()
    return outcome
