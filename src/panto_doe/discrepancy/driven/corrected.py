"""The driven kind's outputs: ``corrected_model.yaml`` (the system block with sources), the
comparison panel, and its entries of ``discrepancy.json`` (method, filter, interpolation,
parameter units, the held-out record's gap)."""

from __future__ import annotations

from dataclasses import dataclass

from panto_doe.discrepancy import measurement
from panto_doe.discrepancy.driven.filtering import HALF_GAIN_SIGMA_S, TRUNCATE
from panto_doe.discrepancy.driven.held_out import gap_of, predict_record
from panto_doe.discrepancy.driven.problem import DrivenSetup
from panto_doe.discrepancy.driven.schema import (
    NAME,
    OPTIONAL_SYSTEM_FIELDS,
    SYSTEM_FIELDS,
    DrivenExperiment,
    parameter_units,
)
from panto_doe.discrepancy.fitting import Problem, noise_std


def corrected_system_doc(exp: DrivenExperiment, values: dict[str, float], summary: dict) -> dict:
    """``corrected_model.yaml`` of a driven experiment: the system block with sources."""
    fitted = set(summary["fitted"])
    if exp.method == "inverse_dynamics" and "preload" not in (summary["named_effect"] or ""):
        fitted.discard("preload_N")  # refitted as the sensor's bias (bias_spec), no force
        values = {**values, "preload_N": exp.system["preload_N"]}
    system = {}
    for name in SYSTEM_FIELDS + OPTIONAL_SYSTEM_FIELDS:
        value = float(values[name])
        src = (
            f"discrepancy: fitted ({summary['named_effect'] or 'base model refit'}) to "
            f"{exp.runs[0].data_path.name}"
            if name in fitted or name in exp.refit
            else f"experiment file {exp.path.name}"
        )
        system[name] = {"value": value, "source": src}
    return {
        "name": f"{exp.path.stem}_corrected",
        "kind": NAME,
        "description": f"driven system corrected by the discrepancy workflow from "
        f"{exp.path.name}: verdict {summary['verdict']}, named effect "
        f"{summary['named_effect']}",
        "units": parameter_units(exp),
        "system": system,
    }


@dataclass
class DrivenOutputs:
    """Kind-specific parts of the outputs: corrected model, curves, summary additions."""

    exp: DrivenExperiment
    setup: DrivenSetup

    @property
    def unit(self) -> str:
        return self.exp.units[
            "force_N" if self.setup.method == "inverse_dynamics" else "position_m"
        ]

    def corrected_doc(self, values: dict[str, float], summary: dict) -> dict:
        return corrected_system_doc(self.exp, values, summary)

    def curves(self, problem: Problem, base_pred, corr_pred) -> list[dict]:
        what = "force" if self.setup.method == "inverse_dynamics" else "position"
        return [
            {
                "title": f"driven ({self.setup.method}): {what}",
                "x": problem.t,
                "xlabel": "time [s]",
                "ylabel": f"{what} [{self.unit}]",
                "measured": problem.y,
                "base": base_pred,
                "corrected": corr_pred,
            }
        ]

    def summary(self, problem: Problem, base_values, corrected_values, named) -> dict:
        exp, setup = self.exp, self.setup
        why = (
            "declared in the experiment file"
            if exp.method_given
            else "the default (no method: in the experiment file)"
        )
        out = {
            "method": setup.method,
            "method_reason": why,
            "differentiator": (
                f"Gaussian filter L of width {setup.window:.3g} samples (zero phase, gain 1/2 "
                f"at {HALF_GAIN_SIGMA_S / (setup.window * setup.inverse.dt):.3g} Hz, truncated at "
                f"{TRUNCATE:g} widths) and its exact first and second derivatives; the "
                "measured force filtered by the same L"
            ),
            "substeps": setup.substeps if setup.method == "output_error" else None,
            "input_interpolation": (
                {"method": setup.interpolation, "reason": setup.interpolation_reason}
                if setup.method == "output_error"
                else None
            ),
            "parameter_units": parameter_units(exp),
            "base_refit": {k: v for k, v in base_values.items() if k in exp.refit},
        }
        if setup.method == "inverse_dynamics":  # the nuisances refitted with the base values
            out["force_bias_N"] = base_values["preload_N"] - exp.system["preload_N"]
            out["force_timing_s"] = base_values[measurement.DELAY]
        out["notes"] = list(setup.notes)
        if exp.validation is not None:
            table = exp.validation.table
            sigma = noise_std(
                table["position_m" if setup.method == "output_error" else "force_N"].to_numpy()
            )
            gaps = {}
            for label, values in (("before", base_values), ("after", corrected_values)):
                _, meas, pred = predict_record(exp, setup, table, values)
                gaps[label] = gap_of(meas, pred, sigma)
            out["validation_gap"] = {
                "record": str(exp.validation.data_path),
                "rows": list(exp.validation_rows) if exp.validation_rows else None,
                "before": gaps["before"]["nrmse"],
                "after": gaps["after"]["nrmse"],
                "before_raw": gaps["before"]["nrmse_raw"],
                "after_raw": gaps["after"]["nrmse_raw"],
                "rms_before": gaps["before"]["rms"],
                "rms_after": gaps["after"]["rms"],
                "unit": self.unit,
                "model_after": named or "base model (refitted)",
            }
        return out
