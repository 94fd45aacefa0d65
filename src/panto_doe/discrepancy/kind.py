"""What a kind of experiment declares: :class:`ExperimentKind`.

Each kind is one module with a ``KIND`` (rig: :mod:`.rig_kind`, line test: :mod:`.line_kind`,
driven: :mod:`.driven`) and one line in :data:`panto_doe.discrepancy.kinds.EXPERIMENT_KINDS`;
the workflow (:mod:`.workflow`) reads the kind from there and branches on nothing else.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from panto_doe.discrepancy.case import Case
from panto_doe.discrepancy.effect_types import Effect
from panto_doe.discrepancy.experiment_file import Run, SensorPrior
from panto_doe.discrepancy.fitting import Problem
from panto_doe.discrepancy.search import SearchOutcome


class KindExperiment(Protocol):
    """What the workflow reads of every kind's validated experiment (the rest is the
    kind's own)."""

    path: Path
    kind: str
    runs: tuple[Run, ...]
    refit: tuple[str, ...]
    sensor: SensorPrior
    candidates: tuple[str, ...]


def no_review(exp: Any, problem: Problem, outcome: SearchOutcome) -> None:
    """A kind that reviews no outcome."""


@dataclass(frozen=True)
class ExperimentKind:
    """What a kind of experiment declares (one instance per kind module, named ``KIND``).

    Attributes
    ----------
    name : str
        The experiment file's ``kind:``.
    load : callable
        ``load(path, raw) -> experiment``: the validated experiment of the file ``path``'s
        parsed mapping ``raw`` (``candidates:`` taken out and checked by the loader); an
        :class:`panto_doe.errors.InputError` on bad input, the record's plausibility
        against the declared model included.
    build_case : callable
        ``build_case(experiment) -> Case``: the problem, its candidate library, seeds,
        refits, fingerprint, the plausibility of fitted values (``Case.plausible``) and the
        kind's outputs (``Case.outputs``, a :class:`~panto_doe.discrepancy.case.KindOutputs`).
    candidates : callable
        ``candidates() -> effects``: the kind's own candidate effects, with the bounds of a
        unit record (for listing and for checking ``candidates:``; the measurement chain's
        are added by :mod:`panto_doe.discrepancy.candidates`).
    senses_mass : bool
        The record's force sensors carry a known mass (the ``sensor_inertia`` candidate).
    review : callable
        ``review(experiment, problem, outcome)``: the kind's second look at the search's
        outcome (in place), e.g. a line test's span-periodic residual.
    """

    name: str
    load: Callable[[Path, dict], KindExperiment]
    build_case: Callable[[Any], Case]
    candidates: Callable[[], tuple[Effect, ...]]
    senses_mass: bool = False
    review: Callable[[Any, Problem, SearchOutcome], None] = no_review
