"""``panto-doe analyze`` of a SALib sample evaluated outside: ``design.csv`` (written by
``panto-doe design``) with a response column added, beside the ``study.lock.yaml`` that
names its design.

The lock gives the design type, its options, the factors and the seed; the sample is drawn
again from them and the table's factor columns must hold it, row by row in ``std_order``
(a table edited, cut or sorted otherwise would give indices of another sample). The
analysis is the study's own (:func:`panto_doe.study.analysis.write_sample_analysis`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from panto_doe.doe.designs.design import Design
from panto_doe.doe.designs.registry import DESIGN_TYPES, SAMPLE_ANALYSIS_NAMES
from panto_doe.errors import InputError, nearest
from panto_doe.results_folder import LOCK_FILE, read_lock
from panto_doe.study.binding import to_factor
from panto_doe.study.schema import FactorSpec

#: How far a factor value of the table may be from the sample, as a share of the factor's
#: range: a value written back with 7 significant digits still matches; two points of a
#: Sobol' or Morris sample lie further apart.
MATCH_SHARE_OF_RANGE = 1e-6
ALLOWED = "--factors A,B,… for a two-level table, or a table beside the study.lock.yaml of "
ALLOWED += f"a {' or '.join(SAMPLE_ANALYSIS_NAMES)} design"


@dataclass(frozen=True)
class Sample:
    """The SALib sample a table comes from: its analysis and the design drawn again."""

    analysis: str
    design: Design
    lock: Path


def sample_of(table: Path, factors: Sequence[str] | None) -> Sample | None:
    """The SALib sample beside ``table`` (its folder's ``study.lock.yaml``); None for a
    table analysed by its ``factors`` (two-level), with or without a lock.

    Raises
    ------
    InputError
        No factors and no lock of a SALib sample beside the table.
    """
    lock_path = table.parent / LOCK_FILE
    lock = read_lock(table.parent) if lock_path.is_file() else {}
    kind = str((lock.get("study") or {}).get("design", {}).get("type")) if lock else None
    if kind is not None and kind not in DESIGN_TYPES:  # a lock of another panto_doe version
        raise InputError(
            "unknown design type", file=str(lock_path), field="study.design.type", value=kind
        )
    analyses = DESIGN_TYPES[kind].analyses if kind is not None else ()
    analysis = next((a for a in analyses if a in SAMPLE_ANALYSIS_NAMES), None)
    if analysis is None:
        if factors is not None:
            return None
        why = (
            f"the design in {lock_path} is {kind}, not a SALib sample"
            if kind
            else f"no {LOCK_FILE} beside the table names its design"
        )
        raise InputError(
            f"no --factors given, and {why}",
            file=str(table),
            field="--factors",
            value=kind,
            allowed=ALLOWED,
        )
    try:
        specs = [FactorSpec.model_validate(f) for f in lock["study"]["factors"]]
        options = DESIGN_TYPES[kind].options.model_validate(lock["design_options"])
        seed = int(lock["seed"])
    except (KeyError, TypeError, ValueError) as error:  # pydantic's errors are ValueErrors
        raise InputError(f"unreadable lock file: {error}", file=str(lock_path)) from None
    build = DESIGN_TYPES[kind].build
    assert build is not None  # a SALib design type has a builder
    design = build(tuple(to_factor(s) for s in specs), options, seed)
    _check_factor_names(design, factors, table)
    return Sample(analysis, design, lock_path)


def _check_factor_names(design: Design, factors: Sequence[str] | None, table: Path) -> None:
    """``--factors``, when given with a sample, names its factors (all of them)."""
    if factors is None:
        return
    names = design.factor_names
    for name in factors:
        if name not in names:
            guess = nearest(name, names)
            raise InputError(
                "not a factor of the sample" + (f"; did you mean '{guess}'?" if guess else ""),
                file=str(table),
                field="--factors",
                value=name,
                allowed=", ".join(names),
            )
    if sorted(factors) != sorted(names):
        raise InputError(
            "the indices apportion the response among every factor of the sample",
            file=str(table),
            field="--factors",
            value=",".join(factors),
            allowed=f"all of {', '.join(names)}, or no --factors",
        )


def read_sample_table(table: Path, sample: Sample) -> pd.DataFrame:
    """The table, checked to hold the sample's points in ``std_order``."""
    try:
        data = pd.read_csv(table)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as error:
        message = f"cannot read the table: {error}"
        raise InputError(message, file=str(table), allowed="CSV") from None
    design = sample.design
    expected = design.natural.sort_values("std_order")
    missing = [c for c in ("std_order", *design.factor_names) if c not in data.columns]
    if missing or len(data) != len(expected):
        raise InputError(
            f"not the {design.kind} sample of {sample.lock}: "
            + (f"no column {missing[0]}" if missing else f"{len(data)} rows"),
            file=str(table),
            allowed=f"the {len(expected)} rows of its design.csv with a response column added",
        )
    given = data.sort_values("std_order")
    for factor in design.factors:
        gap = np.abs(given[factor.name].to_numpy(float) - expected[factor.name].to_numpy(float))
        bad = np.flatnonzero(~(gap <= MATCH_SHARE_OF_RANGE * (factor.high - factor.low)))
        if len(bad):
            row = given.iloc[bad[0]]
            raise InputError(
                f"not the {design.kind} sample of {sample.lock}: {factor.name} differs at "
                f"std_order {row['std_order']}",
                file=str(table),
                field=factor.name,
                value=row[factor.name],
                allowed=f"{float(expected[factor.name].iloc[bad[0]]):.12g} (the sample's value)",
            )
    return data


def factors_table(design: Design) -> pd.DataFrame:
    """One row per factor of the sample: its range and unit."""
    return pd.DataFrame(
        [{"factor": f.name, "low": f.low, "high": f.high, "unit": f.unit} for f in design.factors]
    )
