"""Experiment kinds ``free_decay`` and ``force_displacement``: the head-suspension rig.

The file's schema is :mod:`panto_doe.discrepancy.experiment`'s, the fitting problem
:mod:`panto_doe.discrepancy.rig_problem`'s (the fast rig), the corrected model a parameter
set (:mod:`panto_doe.discrepancy.corrected_set`).
"""

from __future__ import annotations

from panto_doe.discrepancy.case import Case, refit_specs
from panto_doe.discrepancy.corrected_set import ParameterSetOutputs
from panto_doe.discrepancy.effects import effects_for
from panto_doe.discrepancy.experiment import Experiment, load_rig
from panto_doe.discrepancy.kind import ExperimentKind
from panto_doe.discrepancy.plausibility import mechanism_checks
from panto_doe.discrepancy.rig_problem import rig_fingerprint, rig_problem, rig_seeds

#: The channel of each rig kind: (unit, axis title, the record's column drawn against).
CHANNELS = {
    "free_decay": ("m", "compression [m]", None),
    "force_displacement": ("N", "force [N]", "displacement_m"),
}


def rig_outputs(exp: Experiment, dotted: dict[str, str]) -> ParameterSetOutputs:
    """The corrected parameter set (the values the file's ``suspension:`` states are its
    given ones) and the channel's panels."""
    unit, ylabel, along = CHANNELS[exp.kind]
    given = {dotted.get(name, name) for name in exp.suspension_given}
    return ParameterSetOutputs(exp, dotted, given, unit, ylabel, along=along)


def rig_case(exp: Experiment) -> Case:
    """The workflow's case of a rig record: the fast rig's problem, the library of the
    kind, seeds from the record's fingerprint, the mechanism's plausibility."""
    problem = rig_problem(exp)
    fp = rig_fingerprint(exp, problem)
    dotted = {name: f"head_suspension.{name}" for name in problem.base}
    table = exp.runs[0].table
    return Case(
        problem,
        effects_for(exp.kind),
        rig_seeds(exp, problem, fp),
        refit_specs(exp.path, exp.refit),
        fp,
        dotted,
        outputs=rig_outputs(exp, dotted),
        plausible=mechanism_checks(
            table["time_s"].to_numpy(), table["displacement_m"].to_numpy(), problem.base
        ),
        tolerance=exp.tolerance,
    )


def _rig_kind(name: str) -> ExperimentKind:
    return ExperimentKind(
        name=name, load=load_rig, build_case=rig_case, candidates=lambda: effects_for(name)
    )


KINDS = (_rig_kind("free_decay"), _rig_kind("force_displacement"))
