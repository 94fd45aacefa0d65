"""The kinds of experiment: :data:`EXPERIMENT_KINDS`, the experiment file's ``kind:`` →
its :class:`~panto_doe.discrepancy.kind.ExperimentKind`.

Add a kind: one module declaring its ``KIND`` (its file schema and loader, its case —
problem, candidate library, seeds, plausibility, outputs — its candidates for listing, and
optionally a review of the search's outcome), and its line here.
"""

from __future__ import annotations

from panto_doe.discrepancy import driven, line_kind, rig_kind
from panto_doe.discrepancy.kind import ExperimentKind

EXPERIMENT_KINDS: dict[str, ExperimentKind] = {
    k.name: k for k in (*rig_kind.KINDS, line_kind.KIND, driven.KIND)
}

__all__ = ["EXPERIMENT_KINDS"]
