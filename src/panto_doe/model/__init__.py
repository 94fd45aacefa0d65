"""Pantograph–catenary model in Exudyn (the only package that imports exudyn).

Public API::

    load_parameter_set(name_or_path) -> Parameters
    list_parameter_sets() -> list[str]
    load_table2_ranges(path=...) -> dict[str, FactorRange]
    Parameters.with_overrides({dotted: value}) / .to_dict() / .source(path)
    RunConditions(speed_kmh, n_spans=12, eval_spans=None, lowpass_hz=20, time_step_s=None, ...)
    simulate(parameters, run) -> SimulationResult(.timeseries, .metrics, .run, .band)
    evaluate({"parameter_set", "overrides", "run"}) -> dict[str, float]
    build_model(parameters, run, force_backend=None) -> BuiltModel
    suspension_force(math, z, zdot, p)  (forces.py; PYTHON_MATH, NUMPY_MATH, symbolic_math())
"""

from panto_doe.model.assembly import BuiltModel, build_model
from panto_doe.model.evaluate import evaluate, flatten_metrics
from panto_doe.model.forces import (
    NUMPY_MATH,
    PYTHON_MATH,
    contact_force,
    frame_force,
    suspension_force,
    symbolic_math,
)
from panto_doe.model.parameters import (
    FactorRange,
    Parameters,
    list_parameter_sets,
    load_parameter_set,
    load_table2_ranges,
)
from panto_doe.model.run import RunConditions
from panto_doe.model.simulate import SimulationError, SimulationResult, simulate

__all__ = [
    "NUMPY_MATH",
    "PYTHON_MATH",
    "BuiltModel",
    "FactorRange",
    "Parameters",
    "RunConditions",
    "SimulationError",
    "SimulationResult",
    "build_model",
    "contact_force",
    "evaluate",
    "flatten_metrics",
    "frame_force",
    "list_parameter_sets",
    "load_parameter_set",
    "load_table2_ranges",
    "simulate",
    "suspension_force",
    "symbolic_math",
]
