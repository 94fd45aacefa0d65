"""The outputs of a kind whose base model is a parameter set (rig and line tests):
``corrected_model.yaml`` as a parameter set ``panto-doe simulate`` accepts, and the
comparison figure's panels, one per channel."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from panto_doe.discrepancy.experiment import Experiment
from panto_doe.discrepancy.fitting import Problem
from panto_doe.model.parameters import load_parameter_set
from panto_doe.resources import DEFAULT_PARAMETER_SET

#: The end stop's stiffness of a suspension without one: the spring's (the law's rule).
END_STOP_PATH = "head_suspension.end_stop_stiffness_N_per_m"


@dataclass
class ParameterSetOutputs:
    """:class:`~panto_doe.discrepancy.case.KindOutputs` of a parameter-set kind.

    ``dotted``: the problem's parameter names → dotted paths of the set; ``given``: the
    dotted paths whose values the experiment file states; ``keep_regularisation``: whether
    the friction regularisation velocity is the set's to correct (a line test's model is the
    set's; the rig's is a numerical choice of each model); ``along``: the record's column the
    panels are drawn against (None: time); ``ylabel``: the channel's axis title.
    """

    exp: Experiment
    dotted: dict[str, str]
    given: set[str]
    unit: str
    ylabel: str
    keep_regularisation: bool = False
    along: str | None = None

    def corrected_doc(self, values: dict[str, float], summary: dict) -> dict:
        """Base parameter set with the corrected values; a YAML ``panto-doe simulate``
        accepts."""
        exp = self.exp
        base = load_parameter_set(exp.parameter_set or DEFAULT_PARAMETER_SET)
        fitted = {*summary["fitted"], *exp.refit}
        changed = self._changed(values, base.to_dict(), fitted)
        params: dict[str, dict] = {}
        for path, value in base.to_dict().items():
            group, key = path.split(".", 1)
            if path in changed:
                name = next((n for n, p in self.dotted.items() if p == path), path)
                src = (
                    f"discrepancy: fitted ({summary['named_effect']}) to "
                    f"{exp.runs[0].data_path.name}"
                    if name in fitted or path in fitted
                    else f"experiment file {exp.path.name}"
                )
                params.setdefault(group, {})[key] = {"value": changed[path], "source": src}
            else:
                params.setdefault(group, {})[key] = {"value": value, "source": base.source(path)}
        doc = {
            "name": f"{base.name}_corrected",
            "description": f"{base.name} corrected by the discrepancy workflow from "
            f"{exp.path.name}: verdict {summary['verdict']}, named effect "
            f"{summary['named_effect']}",
            "parameters": params,
        }
        if exp.rig is not None:
            doc["rig"] = {
                "mass_kg": exp.rig.mass_kg,
                "static_load_N": exp.rig.static_load_N,
                "initial_compression_m": exp.rig.initial_compression_m,
            }
        return doc

    def _changed(
        self, values: dict[str, float], flat: dict[str, float], fitted: set[str]
    ) -> dict[str, float]:
        """The set's values the correction changes: measured (given) or fitted ones."""
        changed = {}
        for name, value in values.items():
            path = self.dotted.get(name, name)
            if path not in flat or not (path in self.given or name in fitted or path in fitted):
                continue  # a default of the rig model, not a measured value: the set's stays
            if path == END_STOP_PATH and value == 0.0:
                value = values.get("stiffness_N_per_m", flat["head_suspension.stiffness_N_per_m"])
            if not self.keep_regularisation and path.endswith(
                "friction_regularisation_velocity_m_per_s"
            ):
                continue  # a numerical choice of each model, not a property of the suspension
            changed[path] = float(value)
        return changed

    def curves(self, problem: Problem, base_pred: np.ndarray, corr_pred: np.ndarray) -> list[dict]:
        """One panel per channel, against time or the record's ``along`` column."""
        curves = []
        for c in np.unique(problem.channel):
            idx = problem.channel == c
            if self.along is not None:
                x = self.exp.runs[0].table[self.along].to_numpy()
                xlabel = f"{self.along.removesuffix('_m')} [m]"
            else:
                x, xlabel = problem.t[idx], "time [s]"
            curves.append(
                {
                    "title": f"{self.exp.kind} channel {c}",
                    "x": x,
                    "xlabel": xlabel,
                    "ylabel": self.ylabel,
                    "measured": problem.y[idx],
                    "base": base_pred[idx],
                    "corrected": corr_pred[idx],
                }
            )
        return curves

    def summary(
        self,
        problem: Problem,
        base_values: dict[str, float],
        corrected_values: dict[str, float],
        named: str | None,
    ) -> dict:
        """No entries of its own."""
        return {"notes": []}
