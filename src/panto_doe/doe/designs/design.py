"""The ``Design`` object returned by every design builder, and its assembly.

A design holds two DataFrames with the same rows, sorted by standard order:

* ``coded``: factor columns in coded units (±1, 0 at the centre, ±α on axes);
* ``natural``: factor columns in natural units;

both with the bookkeeping columns ``std_order`` (1-based standard order), ``run_order``
(1-based randomised execution order, drawn from ``seed``; randomised within blocks) and,
where they apply, ``block``, ``replicate``, ``center`` (1 for a centre point) and
``point_type`` (factorial / axial / center for composite designs).

References
----------
Montgomery, D. C. (2013). *Design and Analysis of Experiments*, 8th ed., Wiley,
Sections 1.3 (randomisation, replication, blocking), 6.8 (centre points), 7 (blocking).
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import pandas as pd

from panto_doe.doe.designs.words import alias_chains, defining_relation, signed_name
from panto_doe.doe.factors import Factor, check_factors
from panto_doe.errors import InputError
from panto_doe.io import atomic_write_text

#: Column of every run table: the (randomised) order in which the runs are made.
RUN_ORDER = "run_order"

if TYPE_CHECKING:
    from panto_doe.schema_base import StrictModel

#: What a study gives for each factor of a design type: two bounds (``low``/``high``),
#: levels or bounds (``levels``), or nothing (the design lists its points).
FactorInput = Literal["low_high", "levels", "none"]
#: A problem of a design's options: (path under ``design.options``, message, allowed).
OptionsProblem = tuple[tuple[str | int, ...], str, str]


def package_versions() -> dict[str, str]:
    """Versions of the packages that generate design matrices (stored with each design)."""
    versions = {}
    for package in ("numpy", "scipy", "pydoe"):
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            versions[package] = "not installed"
    return versions


@dataclass(frozen=True)
class Design:
    """An experimental design in coded and natural units.

    Attributes
    ----------
    kind
        Builder that made it (``"full_factorial_2level"``, ``"fractional_factorial"``, …).
    factors
        The factors, in column order.
    coded, natural
        Run tables sorted by ``std_order`` (see the module docstring for the columns).
    seed
        Seed of the run-order randomisation (and of the sampling for Latin hypercubes).
    info
        Builder details: generators, defining relation, resolution, α, package versions.
    """

    kind: str
    factors: tuple[Factor, ...]
    coded: pd.DataFrame
    natural: pd.DataFrame
    seed: int
    info: Mapping[str, object] = field(default_factory=dict)

    @property
    def factor_names(self) -> list[str]:
        """Names of the factor columns."""
        return [f.name for f in self.factors]

    @property
    def n_runs(self) -> int:
        """Number of runs (rows)."""
        return len(self.coded)

    def in_run_order(self, coded: bool = False) -> pd.DataFrame:
        """The run table sorted by ``run_order`` (natural units unless ``coded``)."""
        table = self.coded if coded else self.natural
        return table.sort_values(RUN_ORDER).reset_index(drop=True)

    def runs(self, coded: bool = False) -> list[dict[str, float]]:
        """Factor settings of each run, in run order: ``[{name: value, ...}, ...]``."""
        table = self.in_run_order(coded)
        return [
            {name: float(row[name]) for name in self.factor_names} for _, row in table.iterrows()
        ]

    def factorial_matrix(self) -> np.ndarray:
        """Distinct ±1 factorial runs (centre and axial points removed)."""
        matrix = self.coded[self.factor_names].to_numpy(dtype=float)
        keep = np.all(np.isin(matrix, (-1.0, 1.0)), axis=1)
        return np.unique(matrix[keep], axis=0)

    def defining_relation(self) -> list[str]:
        """Signed words of the defining relation of the factorial runs (``-A:B:C:E``)."""
        words = defining_relation(self.factorial_matrix())
        return [signed_name(s, w, self.factor_names) for s, w in words]

    def alias_structure(self, max_order: int | None = 2) -> pd.DataFrame:
        """Alias chains with signs (see :func:`panto_doe.doe.designs.words.alias_chains`)."""
        words = defining_relation(self.factorial_matrix())
        return alias_chains(words, self.factor_names, max_order)

    def to_csv(self, path: str | Path, coded: bool = False) -> Path:
        """Write the run table (natural units unless ``coded``) atomically."""
        table = self.coded if coded else self.natural
        return atomic_write_text(path, table.to_csv(index=False))


def resolve_seed(seed: int | None) -> int:
    """Return ``seed``, or draw and return a fresh one so that it can be stored."""
    if seed is None:
        return int(np.random.SeedSequence().entropy % (2**63))
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError("seed must be a non-negative integer", field="seed", value=seed)
    return int(seed)


def check_count(value: int, field_name: str, minimum: int) -> int:
    """Validate an integer count such as ``center_points`` or ``replicates``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise InputError(
            f"{field_name} must be an integer >= {minimum}", field=field_name, value=value
        )
    return int(value)


def randomised_run_order(blocks: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """1-based run order: blocks run one after another, runs shuffled within each block."""
    order = np.empty(len(blocks), dtype=int)
    start = 1
    for block in sorted(set(blocks.tolist())):
        rows = np.flatnonzero(blocks == block)
        order[rng.permutation(rows)] = np.arange(start, start + len(rows))
        start += len(rows)
    return order


def assemble(
    kind: str,
    factors: Sequence[Factor],
    base: np.ndarray,
    *,
    center_points: int = 0,
    replicates: int = 1,
    base_blocks: np.ndarray | None = None,
    extra: Mapping[str, np.ndarray] | None = None,
    seed: int | None = None,
    info: Mapping[str, object] | None = None,
) -> Design:
    """Build a :class:`Design` from a coded base matrix.

    Parameters
    ----------
    kind
        Name of the builder.
    factors
        Factors, one per column of ``base``.
    base
        Coded runs of one replicate, in standard order.
    center_points
        Centre points added to each block of each replicate (coded 0, ``center`` = 1).
    replicates
        Number of copies of the whole design (``replicate`` column when > 1).
    base_blocks
        Block label (1, 2, …) of each base run; centre points are added to every block, and
        the blocks of replicate r are numbered after those of replicate r − 1.
    extra
        Further per-base-run columns (``point_type``); centre points get ``"center"``.
    seed
        Seed of the randomisation (drawn and stored when None).
    info
        Builder details stored in ``Design.info``.
    """
    factors = check_factors(factors)
    center_points = check_count(center_points, "center_points", 0)
    replicates = check_count(replicates, "replicates", 1)
    seed = resolve_seed(seed)
    base = np.asarray(base, dtype=float)
    n_base, k = base.shape
    if k != len(factors):
        raise InputError("design columns do not match the factors", field="factors", value=k)
    blocks = np.ones(n_base, dtype=int) if base_blocks is None else np.asarray(base_blocks)
    block_ids = sorted(set(blocks.tolist()))

    rows, row_blocks, row_reps, row_centre = [], [], [], []
    extra_rows: dict[str, list[object]] = {name: [] for name in (extra or {})}
    for rep in range(1, replicates + 1):
        # Blocks of different replicates are different blocks (labels continue).
        offset = (rep - 1) * len(block_ids) if len(block_ids) > 1 else 0
        rows.append(base)
        row_blocks += list(blocks + offset)
        row_centre += [0] * n_base
        for name, values in (extra or {}).items():
            extra_rows[name] += list(np.asarray(values))
        for block in block_ids:
            rows.append(np.zeros((center_points, k)))
            row_blocks += [block + offset] * center_points
            row_centre += [1] * center_points
            for name in extra_rows:
                extra_rows[name] += ["center"] * center_points
        row_reps += [rep] * (n_base + center_points * len(block_ids))
    matrix = np.vstack(rows)
    n = len(matrix)
    rng = np.random.default_rng(seed)
    block_column = np.asarray(row_blocks)
    # Replicates are run in random order together (completely randomised) unless blocked.
    run_order = randomised_run_order(block_column, rng)

    meta = pd.DataFrame({"std_order": np.arange(1, n + 1), RUN_ORDER: run_order})
    if len(block_ids) > 1:
        meta["block"] = block_column
    if replicates > 1:
        meta["replicate"] = row_reps
    if center_points > 0:
        meta["center"] = row_centre
    for name, values in extra_rows.items():
        meta[name] = values
    coded = meta.copy()
    natural = meta.copy()
    for j, f in enumerate(factors):
        coded[f.name] = matrix[:, j]
        natural[f.name] = f.to_natural(matrix[:, j])
    details = {"versions": package_versions(), **(info or {})}
    return Design(kind, factors, coded, natural, seed, details)


@dataclass(frozen=True)
class DesignType:
    """A design type as a study names it (``design: {type: NAME, options: {...}}``).

    Everything the study layer needs to know of a design lives here, so that adding a
    design is one module (its builder and its ``DesignType``) and one line in
    :data:`panto_doe.doe.designs.registry.DESIGN_TYPES`.

    Attributes
    ----------
    name
        The ``design.type`` of a study file.
    options
        The schema of ``design.options`` (a :class:`~panto_doe.schema_base.StrictModel`).
    build
        ``build(factors, options, seed) -> Design``; None for a design that lists its points
        itself (explicit cases, the model as it is).
    points
        ``points(levels_per_factor, options)``: the number of design points from the options
        alone (nothing built; a two-bound factor counts 2 levels), None when only the builder
        can tell.
    analyses
        Analyses that fit the design, the first being the default.
    min_factors
        Least number of factors (0: the design takes none).
    factor_input
        What each factor must give (see :data:`FactorInput`).
    two_level
        The runs are ±1 factorial points: their defining relation is listed.
    crossed
        The points may be crossed with several run conditions (speeds).
    distributions
        Factors may carry a sampling distribution.
    check
        Consistency checks of the options beyond their schema, or None.
    default_analyses
        The default analyses from the factors' level counts, when they depend on them.
    """

    name: str
    options: type[StrictModel]
    build: Callable[[tuple[Factor, ...], Any, int], Design] | None
    points: Callable[[Sequence[int], Any], int | None]
    analyses: tuple[str, ...]
    min_factors: int = 1
    factor_input: FactorInput = "low_high"
    two_level: bool = False
    crossed: bool = False
    distributions: bool = False
    check: Callable[[Any], list[OptionsProblem]] | None = None
    default_analyses: Callable[[Sequence[int]], tuple[str, ...]] | None = None

    def defaults(self, levels_per_factor: Sequence[int]) -> tuple[str, ...]:
        """The analyses run when a study names none."""
        if self.default_analyses is not None:
            return self.default_analyses(levels_per_factor)
        return self.analyses[:1]
