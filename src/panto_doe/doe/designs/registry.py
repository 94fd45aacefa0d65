"""The design types a study can name, each with its options, builder and fitting analyses.

:data:`DESIGN_TYPES` is the one list the study layer reads (schema, checks, binding,
analysis). A new design is a module with its builder and a
:class:`~panto_doe.doe.designs.design.DesignType`, plus its line in :data:`DESIGN_TYPES`
(see :mod:`panto_doe.doe.designs.definitive_screening`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

from pydantic import Field

from panto_doe.doe.designs import (
    box_behnken,
    central_composite,
    fold_over,
    fractional_factorial,
    full_factorial_2level,
    general_full_factorial,
    latin_hypercube,
    plackett_burman,
)
from panto_doe.doe.designs.definitive_screening import DEFINITIVE_SCREENING
from panto_doe.doe.designs.design import Design, DesignType, OptionsProblem
from panto_doe.doe.designs.fractional_factorial import minimum_aberration_generators
from panto_doe.doe.designs.morris_design import MORRIS
from panto_doe.doe.designs.sobol_design import SOBOL
from panto_doe.doe.factors import Factor
from panto_doe.errors import InputError
from panto_doe.schema_base import NAME_PATTERN, StrictModel

#: The analyses of :mod:`panto_doe.doe.analysis` a study can ask for.
#: Analyses of SALib samples (:data:`panto_doe.doe.analysis.SAMPLE_ANALYSES`).
SAMPLE_ANALYSIS_NAMES = ("sobol", "morris")
ANALYSES = ("effects", "anova", "response_surface", "sensitivity", *SAMPLE_ANALYSIS_NAMES)
#: Analyses of two-level designs.
FACTORIAL_ANALYSES = ("effects", "anova")

CENTER_POINTS = Field(default=0, ge=0, le=100, description="centre points, 0–100")


class TwoLevelOptions(StrictModel):
    """Options of a two-level full factorial."""

    center_points: int = CENTER_POINTS
    replicates: int = Field(default=1, ge=1, le=20, description="replicates, 1–20")


class FullFactorialOptions(StrictModel):
    """Options of a general (mixed-level) full factorial."""

    replicates: int = Field(default=1, ge=1, le=20, description="replicates, 1–20")


class FractionalOptions(StrictModel):
    """Options of a two-level fractional factorial: generators or a resolution."""

    generators: list[str] | None = Field(
        default=None,
        min_length=1,
        description="generators like 'E = ABC' (factor names of the study)",
    )
    resolution: int | None = Field(default=None, ge=3, le=6, description="3, 4, 5 or 6")
    center_points: int = CENTER_POINTS
    fold_over: bool = Field(default=False, description="true or false")


class PlackettBurmanOptions(StrictModel):
    """Options of a Plackett–Burman screening design."""

    center_points: int = CENTER_POINTS


class LhsOptions(StrictModel):
    """Options of a Latin hypercube."""

    samples: int = Field(ge=2, le=100_000, description="number of points, ≥ 2")
    optimization: Literal["random-cd"] | None = Field(
        default="random-cd", description="random-cd (scipy.stats.qmc) or null"
    )


class CcdOptions(StrictModel):
    """Options of a central composite design."""

    kind: Literal["circumscribed", "inscribed", "face-centred"] = Field(
        default="circumscribed", description="circumscribed, inscribed or face-centred"
    )
    alpha: Literal["rotatable", "orthogonal", "face"] | float = Field(
        default="rotatable", description="rotatable, orthogonal, face or a number > 0"
    )
    center_points: int = Field(default=4, ge=0, le=100, description="centre points, 0–100")


class BoxBehnkenOptions(StrictModel):
    """Options of a Box–Behnken design."""

    center_points: int = Field(default=3, ge=0, le=100, description="centre points, 0–100")


class CaseSpec(StrictModel):
    """A named design point: factor name → value."""

    name: str = Field(pattern=NAME_PATTERN, max_length=40, description="a name like worn")
    values: dict[str, float] = Field(default_factory=dict, description="factor name → number")


class CasesOptions(StrictModel):
    """Options of an explicit list of named cases."""

    cases: list[CaseSpec] = Field(min_length=1, description="a list of {name, values}")


class NoOptions(StrictModel):
    """A single point, the model as it is: no options."""


def _fractional(factors: tuple[Factor, ...], options: FractionalOptions, seed: int) -> Design:
    design = fractional_factorial(
        factors,
        generators=options.generators,
        resolution_min=options.resolution,
        center_points=options.center_points,
        seed=seed,
    )
    return fold_over(design, seed=seed) if options.fold_over else design


def _fractional_points(levels: Sequence[int], options: FractionalOptions) -> int | None:
    if options.generators is not None:
        p = len(options.generators)
    elif options.resolution is None:
        return None  # neither given: _check_fractional says so
    else:
        try:
            p, _ = minimum_aberration_generators(len(levels), options.resolution)
        except InputError:
            return None
    base = 2 ** max(len(levels) - p, 0)
    return base * (2 if options.fold_over else 1) + options.center_points


def _check_fractional(options: FractionalOptions) -> list[OptionsProblem]:
    """Generators or a resolution; the generators themselves are read by the builder."""
    if (options.generators is None) == (options.resolution is None):
        return [
            (
                (),
                "give generators or resolution (one of them)",
                "generators: ['E = A*B*C', ...] | resolution: 3..6",
            )
        ]
    return []


def _box_behnken_points(levels: Sequence[int], options: BoxBehnkenOptions) -> int:
    """Runs of pydoe's Box–Behnken design: a 2² block on every pair of factors
    (2k(k − 1) runs), or Box and Behnken's smaller published design for 6–16, plus the
    centre points."""
    import pydoe  # deferred: pydoe imports scipy.stats (slow to import)

    k = len(levels)
    pairs = 2 * k * (k - 1)
    base = pairs if k < 3 or k > 16 else len(pydoe.bbdesign(k, center=0))
    return base + options.center_points


def _full_factorial_defaults(levels: Sequence[int]) -> tuple[str, ...]:
    # effects and Lenth need two levels per factor
    return ("response_surface",) if any(n > 2 for n in levels) else ("effects",)


_BUILT_IN = (
    DesignType(
        name="full_factorial_2level",
        options=TwoLevelOptions,
        build=lambda f, o, seed: full_factorial_2level(
            f, center_points=o.center_points, replicates=o.replicates, seed=seed
        ),
        points=lambda levels, o: (2 ** len(levels) + o.center_points) * o.replicates,
        analyses=FACTORIAL_ANALYSES,
        two_level=True,
    ),
    DesignType(
        name="full_factorial",
        options=FullFactorialOptions,
        build=lambda f, o, seed: general_full_factorial(f, replicates=o.replicates, seed=seed),
        points=lambda levels, o: math.prod(levels) * o.replicates,
        analyses=(*FACTORIAL_ANALYSES, "response_surface"),
        factor_input="levels",
        default_analyses=_full_factorial_defaults,
    ),
    DesignType(
        name="fractional_factorial",
        options=FractionalOptions,
        build=_fractional,
        points=_fractional_points,
        analyses=FACTORIAL_ANALYSES,
        min_factors=3,
        two_level=True,
        check=_check_fractional,
    ),
    DesignType(
        name="plackett_burman",
        options=PlackettBurmanOptions,
        build=lambda f, o, seed: plackett_burman(f, center_points=o.center_points, seed=seed),
        points=lambda levels, o: 4 * (len(levels) // 4 + 1) + o.center_points,
        analyses=FACTORIAL_ANALYSES,
        min_factors=2,
        two_level=True,
    ),
    DesignType(
        name="lhs",
        options=LhsOptions,
        build=lambda f, o, seed: latin_hypercube(
            f, o.samples, optimization=o.optimization, seed=seed
        ),
        points=lambda levels, o: o.samples,
        analyses=("sensitivity", "response_surface"),
        distributions=True,
    ),
    DesignType(
        name="ccd",
        options=CcdOptions,
        build=lambda f, o, seed: central_composite(
            f, kind=o.kind, alpha=o.alpha, center_points=o.center_points, seed=seed
        ),
        points=lambda levels, o: 2 ** len(levels) + 2 * len(levels) + o.center_points,
        analyses=("response_surface",),
        min_factors=2,
    ),
    DesignType(
        name="box_behnken",
        options=BoxBehnkenOptions,
        build=lambda f, o, seed: box_behnken(f, center_points=o.center_points, seed=seed),
        points=_box_behnken_points,
        analyses=("response_surface",),
        min_factors=3,
    ),
    DesignType(
        name="cases",
        options=CasesOptions,
        build=None,
        points=lambda levels, o: len(o.cases),
        analyses=(),
        factor_input="none",
        crossed=True,
    ),
    DesignType(
        name="speed_sweep",
        options=NoOptions,
        build=None,
        points=lambda levels, o: 1,
        analyses=(),
        min_factors=0,
        factor_input="none",
        crossed=True,
    ),
)

#: Every design type by its name, in the order error messages list them.
DESIGN_TYPES: dict[str, DesignType] = {
    t.name: t for t in (*_BUILT_IN, DEFINITIVE_SCREENING, SOBOL, MORRIS)
}
