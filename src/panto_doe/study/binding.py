"""Bind a study to the DOE package and to the model.

A study's factors become :class:`panto_doe.doe.factors.Factor` objects, its design block a
``panto_doe.doe.designs`` builder call, and every design point (× every speed of a sweep) the
input dict of :func:`panto_doe.model.evaluate`:
``{"parameter_set": name_or_path, "overrides": {path: value}, "run": {speed_kmh, ...}}``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from panto_doe.doe.designs.registry import DESIGN_TYPES
from panto_doe.doe.factors import Factor
from panto_doe.errors import InputError
from panto_doe.study.checks import RUN_FACTOR_PATHS, speeds_of
from panto_doe.study.loading import LoadedStudy
from panto_doe.study.schema import DistributionSpec, FactorSpec

#: Bookkeeping columns of a design table, before the factor columns.
ID_COLUMNS = ("run_id", "std_order", "run_order")
#: The speed column of every design and run table (unless speed is a factor).
SPEED_COLUMN = "speed_kmh"


@dataclass(frozen=True)
class DesignTable:
    """The runs of a study: one row per run, natural units, standard order.

    Attributes
    ----------
    natural : DataFrame
        ``run_id, std_order, run_order``, design bookkeeping (``block``, ``center``, …,
        ``case``), ``speed_kmh`` and one column per factor named as in the study.
    coded : DataFrame or None
        The same rows in coded units (None for cases and speed sweeps).
    info : dict
        Builder details (generators, defining relation, α, package versions).
    """

    natural: pd.DataFrame
    coded: pd.DataFrame | None
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def run_ids(self) -> list[str]:
        """Run ids in standard order."""
        return self.natural["run_id"].tolist()


def to_factor(spec: FactorSpec) -> Factor:
    """The DOE factor of a study factor (distribution parameters included)."""
    distribution = spec.distribution
    kind = distribution.kind if isinstance(distribution, DistributionSpec) else distribution
    mean = distribution.mean if isinstance(distribution, DistributionSpec) else None
    sd = distribution.sd if isinstance(distribution, DistributionSpec) else None
    return Factor(
        name=spec.name,
        low=spec.low,
        high=spec.high,
        levels=tuple(spec.levels) if spec.levels is not None else None,
        unit=spec.unit,
        distribution=kind,
        mean=mean,
        sd=sd,
    )


def _points_table(loaded: LoadedStudy) -> tuple[pd.DataFrame, pd.DataFrame | None, dict]:
    """Design points (no speeds yet): natural table, coded table, builder info."""
    study, options = loaded.study, loaded.options
    names = [f.name for f in study.factors]
    kind = DESIGN_TYPES[study.design.type]
    if kind.build is None and kind.min_factors == 0:  # the model as it is: one point
        return pd.DataFrame({"case": [study.name]}), None, {}
    if kind.build is None:  # explicit cases
        rows = [{"case": case.name, **{n: case.values[n] for n in names}} for case in options.cases]
        return pd.DataFrame(rows), None, {}
    try:
        design = kind.build(tuple(to_factor(f) for f in study.factors), options, study.design.seed)
    except InputError as error:
        # the builder names its own arguments (generator, alpha, ...): point at the option
        options_fields = type(options).model_fields
        name = error.field if error.field in options_fields else f"{error.field}s"
        where = ("design", "options", name) if name in options_fields else ("design",)
        text = str(error).removesuffix(f" (allowed: {error.allowed})")
        raise loaded.error(
            where, f"the design cannot be built: {text}", allowed=error.allowed
        ) from None
    meta = [c for c in design.natural.columns if c not in names and c not in ID_COLUMNS]
    natural = design.natural.sort_values("std_order")[[*meta, *names]].reset_index(drop=True)
    # 12 significant digits remove the float noise of the coded → natural map (0.1 comes
    # back as 0.10000000000000003); the change is far below any physical resolution.
    natural[names] = natural[names].map(lambda v: float(f"{v:.12g}"))
    coded = design.coded.sort_values("std_order")[[*meta, *names]].reset_index(drop=True)
    info = dict(design.info)
    info["kind"] = design.kind
    if kind.two_level:
        try:
            info["defining_relation"] = design.defining_relation()
        except InputError as error:  # a saturated screening design: 2^d words, not listed
            info["defining_relation"] = f"not listed: {error.message}"
    return natural, coded, info


def design_table(loaded: LoadedStudy) -> DesignTable:
    """All runs of the study: design points × speeds, with run ids and a run order.

    Run ids are ``r0001``, ``r0002``, … in standard order (design point first, then speed),
    so they are stable across reruns of the same study; the run order is randomised with the
    design seed when ``design.randomize`` is true.
    """
    study = loaded.study
    points, coded, info = _points_table(loaded)
    speeds = speeds_of(study)
    speed_factor = any(f.path in RUN_FACTOR_PATHS for f in study.factors)
    frames, coded_frames = [], []
    for speed in speeds or [None]:
        frame = points.copy()
        if not speed_factor:
            frame.insert(1 if "case" in frame.columns else 0, SPEED_COLUMN, speed)
        frames.append(frame)
        if coded is not None:
            coded_frames.append(coded.copy())
    natural = pd.concat(frames, ignore_index=True)
    count = len(natural)
    std_order = np.arange(1, count + 1)
    if study.design.randomize:
        run_order = np.random.default_rng(study.design.seed).permutation(count) + 1
    else:
        run_order = std_order.copy()
    ids = pd.DataFrame(
        {
            "run_id": [f"r{i:04d}" for i in std_order],
            "std_order": std_order,
            "run_order": run_order,
        }
    )
    natural = pd.concat([ids, natural], axis=1)
    coded_table = None
    if coded_frames:
        coded_table = pd.concat([ids, pd.concat(coded_frames, ignore_index=True)], axis=1)
    return DesignTable(natural=natural, coded=coded_table, info=info)


def base_run(loaded: LoadedStudy) -> dict[str, Any]:
    """Run conditions shared by every run (without speed)."""
    run = loaded.study.run
    conditions: dict[str, Any] = {"n_spans": run.n_spans, "eval_spans": list(run.eval_spans)}
    if run.time_step_s is not None:
        conditions["time_step_s"] = run.time_step_s
    if run.lowpass_hz is not None:
        conditions["lowpass_hz"] = run.lowpass_hz
    if run.configuration is not None:
        conditions["configuration"] = run.configuration
    if run.trailing_pantographs_m:
        conditions["trailing_pantographs_m"] = list(run.trailing_pantographs_m)
    return conditions


def run_inputs(loaded: LoadedStudy, table: DesignTable) -> list[dict[str, Any]]:
    """The :func:`panto_doe.model.evaluate` input of every run, in standard order."""
    study = loaded.study
    inputs = []
    for _, row in table.natural.iterrows():
        overrides = dict(study.model.overrides)
        run = base_run(loaded)
        if SPEED_COLUMN in row.index:
            run["speed_kmh"] = float(row[SPEED_COLUMN])
        for factor in study.factors:
            value = float(row[factor.name])
            if factor.path in RUN_FACTOR_PATHS:
                run[factor.path.split(".", 1)[1]] = value
            else:
                overrides[factor.path] = value
        inputs.append({"parameter_set": loaded.parameter_set, "overrides": overrides, "run": run})
    return inputs
