"""What each kind hands the search and the outputs: the :class:`Case` (problem, library,
seeds, refits, and the kind's own outputs, :class:`KindOutputs`).

Defined apart from :mod:`panto_doe.discrepancy.workflow` so that the kinds
(``rig_kind``, ``line_kind``, ``driven``) build their case without importing the
workflow that calls them (one-way imports).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from panto_doe.discrepancy.effects import LIBRARY, Effect, ParamSpec
from panto_doe.discrepancy.fitting import Problem
from panto_doe.errors import InputError

#: Declared accuracy of a base value when the experiment file states none, as a fraction of
#: it (assumed: ±5 %, the usual catalogue tolerance of a spring rate, a damper rate or a
#: preload setting). A fitted change within it is a parameter drift, not a missing effect.
DEFAULT_TOLERANCE = 0.05


class KindOutputs(Protocol):
    """The kind's own parts of the results (``Case.outputs``)."""

    #: Unit of the fitted channel (the residual figure's axis).
    unit: str

    def corrected_doc(self, values: dict[str, float], summary: dict) -> dict:
        """``corrected_model.yaml``: the base model with the corrected ``values``."""
        ...

    def curves(self, problem: Problem, base_pred: np.ndarray, corr_pred: np.ndarray) -> list[dict]:
        """The comparison figure's panels: measured, base and corrected model per channel."""
        ...

    def summary(
        self,
        problem: Problem,
        base_values: dict[str, float],
        corrected_values: dict[str, float],
        named: str | None,
    ) -> dict:
        """Entries the kind adds to ``discrepancy.json``; its ``notes`` (a list) go first."""
        ...


@dataclass
class Case:
    """A kind-specific adapter: problem, library, seeds, refits and the base parameter set.

    ``plausible(values)`` returns why fitted values are physically implausible for the
    experiment, or "" (:mod:`panto_doe.discrepancy.plausibility`); ``tolerance`` is the
    declared accuracy of base values (fraction; others :data:`DEFAULT_TOLERANCE`).
    ``max_nfev``, ``all_pairs``, ``n_pair_finalists``, ``tol`` and ``screen_pairs`` are the
    search's settings (:func:`panto_doe.discrepancy.search.search`).
    """

    problem: Problem
    library: tuple[Effect, ...]
    seeds_of: Callable[[Effect], list[dict[str, float]]]
    refit: tuple[ParamSpec, ...]
    fingerprint: dict
    dotted: dict[str, str]
    max_nfev: int = 30
    all_pairs: bool = True
    n_pair_finalists: int = 3
    tol: float = 1e-8
    screen_pairs: bool = False
    #: the kind's own parts of the results (set by the kind's ``build_case``)
    outputs: KindOutputs | None = None
    plausible: Callable[[dict[str, float]], str] = lambda values: ""
    tolerance: dict[str, float] = field(default_factory=dict)


def refit_specs(path: object, names: tuple[str, ...]) -> tuple[ParamSpec, ...]:
    """Fit specs of the base values ``names`` the experiment file ``path`` refits."""
    specs = {p.name: p for e in LIBRARY for p in e.params}
    out = []
    for name in names:
        if name not in specs:
            raise InputError(
                "parameter cannot be refitted",
                file=str(path),
                field="refit",
                value=name,
                allowed=", ".join(sorted(specs)),
            )
        out.append(specs[name])
    return tuple(out)
