"""Picklable entry point for the DOE runner: a plain dict in, flat float responses out."""

from __future__ import annotations

from typing import Any

from panto_doe.errors import InputError
from panto_doe.model.metrics import STATISTICS, SUM_STD
from panto_doe.model.parameters import Parameters, load_parameter_set
from panto_doe.model.run import RunConditions
from panto_doe.model.simulate import simulate
from panto_doe.resources import DEFAULT_PARAMETER_SET

INPUT_KEYS = ("parameter_set", "overrides", "run")


def flatten_metrics(metrics: dict[str, Any]) -> dict[str, float]:
    """Nested metrics → ``{"total.mean_N": .., ..., "sum_std_N": ..}``."""
    flat = {SUM_STD: float(metrics[SUM_STD])}
    for key, value in metrics.items():
        if isinstance(value, dict):
            flat.update({f"{key}.{stat}": float(value[stat]) for stat in STATISTICS})
        elif key != SUM_STD:
            flat[key] = float(value)
    return flat


def evaluate(inputs: dict[str, Any]) -> dict[str, float]:
    """Run one simulation from ``inputs`` and return flat responses.

    Parameters
    ----------
    inputs : dict
        ``{"parameter_set": name_or_path, "overrides": {dotted path: value},
        "run": {"speed_kmh": ..., "n_spans": ..., ...}}`` (see
        :class:`panto_doe.model.run.RunConditions` for the run keys).

    Returns
    -------
    dict[str, float]
        ``sum_std_N`` and ``{total,front,rear}.{mean_N,std_N,max_N,min_N,stat_max_N,
        stat_min_N,loss_share}``.

    Raises
    ------
    InputError
        Bad parameter set, override or run condition.
    panto_doe.model.simulate.SimulationError
        The run did not converge or hit its time limit.
    """
    _check_inputs(inputs)
    parameters = load_parameter_set(inputs.get("parameter_set", DEFAULT_PARAMETER_SET))
    return evaluate_with(parameters, inputs)


def evaluate_with(parameters: Parameters, inputs: dict[str, Any]) -> dict[str, float]:
    """:func:`evaluate` on a parameter set the caller has loaded (a study loads its set once
    and binds it with :func:`functools.partial`); ``inputs["parameter_set"]`` only names it."""
    _check_inputs(inputs)
    parameters = parameters.with_overrides(dict(inputs.get("overrides") or {}))
    run = RunConditions.from_dict(inputs["run"])
    return flatten_metrics(simulate(parameters, run).metrics)


def _check_inputs(inputs: dict[str, Any]) -> None:
    for key in inputs:
        if key not in INPUT_KEYS:
            raise InputError("unknown input", field=str(key), allowed=", ".join(INPUT_KEYS))
    if "run" not in inputs or not isinstance(inputs["run"], dict):
        raise InputError("missing mapping", field="run", allowed="{speed_kmh: ..., ...}")
