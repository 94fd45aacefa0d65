"""Experiment kind ``line_test``: contact forces of the whole model at one or more speeds.

The file's schema is :mod:`panto_doe.discrepancy.experiment`'s, the fitting problem and the
review of its outcome :mod:`panto_doe.discrepancy.line_problem`'s, the corrected model a
parameter set (:mod:`panto_doe.discrepancy.corrected_set`).
"""

from __future__ import annotations

import dataclasses

from panto_doe.discrepancy.case import Case
from panto_doe.discrepancy.corrected_set import ParameterSetOutputs
from panto_doe.discrepancy.effects import effects_for
from panto_doe.discrepancy.experiment import Experiment, load_line_test
from panto_doe.discrepancy.kind import ExperimentKind
from panto_doe.discrepancy.line_problem import line_case, review_line_outcome

NAME = "line_test"


def line_test_case(exp: Experiment) -> Case:
    """The workflow's case of a line test, its outputs the corrected parameter set (the
    model's friction regularisation is the set's own)."""
    case = line_case(exp)
    outputs = ParameterSetOutputs(
        exp, case.dotted, set(exp.overrides), "N", "contact force [N]", keep_regularisation=True
    )
    return dataclasses.replace(case, outputs=outputs)


KIND = ExperimentKind(
    name=NAME,
    load=load_line_test,
    build_case=line_test_case,
    candidates=lambda: effects_for(NAME),
    senses_mass=True,
    review=review_line_outcome,
)
