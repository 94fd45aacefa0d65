"""Checks of a study that a schema cannot express: consistency between blocks, factor paths
that exist in the parameter set, designs that fit their factors, known response names.

Every problem becomes an :class:`~panto_doe.errors.InputError` with file, line, field, value
and what is allowed; all problems of a file are reported together.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from typing import Any

from panto_doe.doe.designs.registry import DESIGN_TYPES
from panto_doe.errors import InputError, nearest
from panto_doe.report.reference import FACTORS, REFERENCE_NAME, TABLE3_RESPONSE
from panto_doe.study.schema import DistributionSpec, Study
from panto_doe.study.validation import combine, field_path
from panto_doe.yamlsource import Path_t, YamlSource

#: Run-condition fields a factor may vary (``path: run.speed_kmh``).
RUN_FACTOR_PATHS = ("run.speed_kmh",)

#: Largest number of runs a study may ask for (design points × speeds).
MAX_RUNS = 20_000


class _Problems:
    """Collects problems with their YAML locations."""

    def __init__(self, source: YamlSource) -> None:
        self.source = source
        self.items: list[InputError] = []

    def add(self, path: Path_t, message: str, allowed: str, value: Any = None) -> None:
        self.items.append(
            InputError(
                message,
                file=self.source.file,
                line=self.source.line_of(path),
                field=field_path(path),
                value=value,
                allowed=allowed,
            )
        )

    def add_located(self, error: InputError) -> None:
        """Add a model error (field ``run.NAME``) at its place in the study file."""
        path = tuple((error.field or "").split("."))
        self.add(path, error.message, error.allowed or "", error.value)

    def raise_any(self) -> None:
        if self.items:
            raise combine(self.items)


def speeds_of(study: Study) -> list[float]:
    """The speeds of the study in km/h (empty when speed is a factor)."""
    run = study.run
    if run.speed_kmh is not None:
        return [run.speed_kmh]
    if run.speeds_kmh is not None:
        return list(run.speeds_kmh)
    sweep = run.speed_sweep_kmh
    if sweep is None:
        return []
    # rounding to 1e-9 km/h removes float noise of the step arithmetic (150 + 3 × 10.0 …)
    return [round(sweep.start_kmh + i * sweep.step_kmh, 9) for i in range(speed_count(study))]


def speed_count(study: Study) -> int:
    """Number of speeds of the study (1 when speed is a factor or fixed), without listing
    them: a sweep's count is known before its list is made."""
    run = study.run
    if run.speeds_kmh is not None:
        return len(run.speeds_kmh)
    sweep = run.speed_sweep_kmh
    if sweep is None:
        return 1
    return max(round((sweep.stop_kmh - sweep.start_kmh) / sweep.step_kmh) + 1, 0)


def _check_run(study: Study, speed_factor: bool, problems: _Problems) -> None:
    run = study.run
    given = [
        key
        for key in ("speed_kmh", "speeds_kmh", "speed_sweep_kmh")
        if getattr(run, key) is not None
    ]
    if speed_factor and given:
        problems.add(
            ("run", given[0]),
            "speed is a factor (path run.speed_kmh); do not also give it in run",
            "no speed in run when run.speed_kmh is a factor",
        )
    elif not speed_factor and len(given) != 1:
        problems.add(
            ("run", given[1]) if len(given) > 1 else ("run",),
            "give exactly one of speed_kmh, speeds_kmh, speed_sweep_kmh",
            "speed_kmh: 220 | speeds_kmh: [150, 200] | speed_sweep_kmh: {start_kmh, stop_kmh, "
            "step_kmh}",
        )
    sweep = run.speed_sweep_kmh
    if sweep is not None and sweep.stop_kmh < sweep.start_kmh:
        problems.add(
            ("run", "speed_sweep_kmh", "stop_kmh"),
            "the sweep ends below its start",
            f"stop_kmh ≥ start_kmh = {sweep.start_kmh}",
            sweep.stop_kmh,
        )
    if run.speeds_kmh is not None:
        for index, speed in enumerate(run.speeds_kmh):
            if not 0 < speed <= 600:
                problems.add(
                    ("run", "speeds_kmh", index), "speed out of range", "0 < v ≤ 600", speed
                )
        if len(set(run.speeds_kmh)) != len(run.speeds_kmh):
            problems.add(("run", "speeds_kmh"), "a speed appears twice", "distinct speeds")
    _check_run_rules(study, problems)


def _check_run_rules(study: Study, problems: _Problems) -> None:
    """Spans, window, time step and pantograph count by the model's own rules
    (:mod:`panto_doe.model.run`, :data:`panto_doe.model.metrics.MAX_PANTOGRAPHS`)."""
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.metrics import MAX_PANTOGRAPHS
    from panto_doe.model.run import check_spans, check_time_step

    trailing = study.run.trailing_pantographs_m
    if len(trailing) >= MAX_PANTOGRAPHS:
        problems.add(
            ("run", "trailing_pantographs_m"),
            f"{len(trailing)} trailing pantographs",
            f"at most {MAX_PANTOGRAPHS - 1} behind the leading one",
            trailing,
        )

    try:
        check_spans(*resolved_spans(study))
    except InputError as error:
        problems.add_located(error)
    if study.run.time_step_s is not None:
        try:
            check_time_step(study.run.time_step_s)
        except InputError as error:
            problems.add_located(error)


def resolved_spans(study: Study) -> tuple[int, list[int] | None]:
    """``(n_spans, eval_spans)`` of the study, the model's default number of spans when the
    file gives none (the window stays None: :func:`panto_doe.model.run.check_spans` takes
    the two middle spans)."""
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.run import DEFAULT_N_SPANS

    run = study.run
    return (DEFAULT_N_SPANS if run.n_spans is None else run.n_spans), run.eval_spans


def _check_paths(study: Study, parameters: Any, problems: _Problems) -> None:
    """Override and factor paths exist in the parameter set; their values are allowed."""
    parameter_paths = list(parameters.to_dict())
    for key, value in study.model.overrides.items():
        if key not in parameter_paths:
            guess = nearest(key, parameter_paths)
            problems.add(
                ("model", "overrides", key),
                "unknown parameter path" + (f"; did you mean '{guess}'?" if guess else ""),
                "a dotted path of the parameter set",
                key,
            )
        else:
            _check_value(parameters, key, value, ("model", "overrides", key), problems)
    valid = [*parameter_paths, *RUN_FACTOR_PATHS]
    for index, factor in enumerate(study.factors):
        if factor.path not in valid:
            guess = nearest(factor.path, valid)
            problems.add(
                ("factors", index, "path"),
                "unknown parameter path" + (f"; did you mean '{guess}'?" if guess else ""),
                "a dotted path of the parameter set or run.speed_kmh",
                factor.path,
            )
        elif factor.path in study.model.overrides:
            problems.add(
                ("factors", index, "path"),
                "this path is also fixed in model.overrides",
                "a path either varied as a factor or fixed as an override",
                factor.path,
            )
        elif factor.path not in RUN_FACTOR_PATHS:
            for key in ("low", "high"):
                value = getattr(factor, key)
                if value is not None:
                    _check_value(parameters, factor.path, value, ("factors", index, key), problems)
            for level_index, level in enumerate(factor.levels or ()):
                where = ("factors", index, "levels", level_index)
                _check_value(parameters, factor.path, level, where, problems)


def _check_value(
    parameters: Any, path: str, value: float, where: Path_t, problems: _Problems
) -> None:
    """Ask the parameter set whether ``value`` is allowed at ``path``."""
    try:
        parameters.with_overrides({path: value})
    except InputError as error:
        problems.add(where, f"value not allowed for {path}", error.allowed or str(error), value)


def _check_factor_levels(study: Study, problems: _Problems) -> None:
    design = study.design.type
    names: dict[str, int] = {}
    paths: dict[str, int] = {}
    for index, factor in enumerate(study.factors):
        where: Path_t = ("factors", index)
        if factor.name in names:
            problems.add(
                (*where, "name"),
                f"factor name used twice (first factors[{names[factor.name]}])",
                "distinct names",
                factor.name,
            )
        names.setdefault(factor.name, index)
        if factor.path in paths:
            problems.add(
                (*where, "path"),
                f"path varied twice (first factors[{paths[factor.path]}])",
                "distinct paths",
                factor.path,
            )
        paths.setdefault(factor.path, index)
        has_range = factor.low is not None or factor.high is not None
        if has_range and factor.levels is not None:
            problems.add(where, "give low/high or levels, not both", "low and high, or levels")
            continue
        if has_range and (factor.low is None or factor.high is None):
            missing = "high" if factor.high is None else "low"
            problems.add((*where, missing), f"'{missing}' is missing", "low and high together")
            continue
        if has_range and factor.low is not None and factor.high is not None:
            if not factor.low < factor.high:
                problems.add(
                    (*where, "high"), "high must exceed low", f"> low = {factor.low}", factor.high
                )
        if factor.levels is not None and len(set(factor.levels)) != len(factor.levels):
            problems.add((*where, "levels"), "a level appears twice", "distinct levels")
        needs = DESIGN_TYPES[design].factor_input
        if needs == "low_high" and not has_range:
            problems.add(where, f"design {design} needs low and high", "low: ..., high: ...")
        if needs == "levels" and not (has_range or factor.levels):
            problems.add(where, "give levels (or low/high)", "levels: [...] or low/high")
        _check_distribution(study, index, problems)


def _check_distribution(study: Study, index: int, problems: _Problems) -> None:
    factor = study.factors[index]
    spec = factor.distribution
    kind = spec.kind if isinstance(spec, DistributionSpec) else spec
    where: Path_t = ("factors", index, "distribution")
    if kind != "uniform" and not DESIGN_TYPES[study.design.type].distributions:
        sampled = ", ".join(n for n, t in DESIGN_TYPES.items() if t.distributions)
        problems.add(where, f"a distribution applies to {sampled} designs only", "uniform", kind)
    elif kind == "uniform" and isinstance(spec, DistributionSpec):
        if spec.mean is not None or spec.sd is not None:
            problems.add(where, "a uniform distribution takes no mean or sd", "{kind: uniform}")
    elif kind == "lognormal" and factor.low is not None and factor.low <= 0:
        problems.add(
            ("factors", index, "low"), "a lognormal factor must be positive", "low > 0", factor.low
        )


def _check_design(study: Study, options: Any, problems: _Problems) -> None:
    design = study.design.type
    kind = DESIGN_TYPES[design]
    count = len(study.factors)
    if kind.min_factors == 0 and count:
        problems.add(
            ("factors",),
            f"design {design} runs the model as it is: no factors (use design type cases)",
            "no factors",
        )
    elif count < kind.min_factors:
        problems.add(
            ("factors",),
            f"design {design} needs at least {kind.min_factors} factor(s), found {count}",
            f"≥ {kind.min_factors} factors",
        )
    if speed_count(study) > 1 and not kind.crossed:
        crossed = ", ".join(n for n, t in DESIGN_TYPES.items() if t.crossed)
        problems.add(
            ("run",),
            f"several speeds go with designs {crossed}; for {design} give one "
            "speed_kmh or make speed a factor (path run.speed_kmh)",
            "one speed",
        )
    for where, message, allowed in kind.check(options) if kind.check else ():
        problems.add(("design", "options", *where), message, allowed)
    if design == "cases":
        _check_cases(study, options, problems)


def _check_cases(study: Study, options: Any, problems: _Problems) -> None:
    names = [f.name for f in study.factors]
    seen: set[str] = set()
    for index, case in enumerate(options.cases):
        where: Path_t = ("design", "options", "cases", index)
        if case.name in seen:
            problems.add((*where, "name"), "case name used twice", "distinct names", case.name)
        seen.add(case.name)
        for key in case.values:
            if key not in names:
                guess = nearest(key, names)
                problems.add(
                    (*where, "values", key),
                    "not a factor of the study" + (f"; did you mean '{guess}'?" if guess else ""),
                    ", ".join(names),
                    key,
                )
        missing = [n for n in names if n not in case.values]
        if missing:
            problems.add(
                (*where, "values"),
                f"missing value(s) for {', '.join(missing)}",
                "a value for every factor",
            )


def _check_responses(study: Study, metric_names: Collection[str], problems: _Problems) -> None:
    seen: set[str] = set()
    for index, name in enumerate(study.responses):
        if name not in metric_names:
            guess = nearest(name, metric_names)
            problems.add(
                ("responses", index),
                "unknown response" + (f"; did you mean '{guess}'?" if guess else ""),
                ", ".join(sorted(metric_names)),
                name,
            )
        if name in seen:
            problems.add(("responses", index), "response listed twice", "distinct names", name)
        seen.add(name)


def _check_analysis(study: Study, problems: _Problems) -> None:
    fitting = DESIGN_TYPES[study.design.type].analyses
    for index, model in enumerate(study.analysis.models or ()):
        if model not in fitting:
            problems.add(
                ("analysis", "models", index),
                f"analysis {model} does not fit design {study.design.type}",
                ", ".join(fitting) or "none ([])",
                model,
            )


def _check_optimize(study: Study, problems: _Problems) -> None:
    """The ``analysis.optimize`` goals: known responses, once each, limits in order."""
    optimize = study.analysis.optimize
    if optimize is None:
        return
    # deferred: doe.analysis loads statsmodels, scipy.stats and matplotlib, which
    # a study without goals does not need before its runs
    from panto_doe.doe.analysis.desirability import Goal

    where = ("analysis", "optimize")
    models = study.analysis.models
    if models is None:
        models = DESIGN_TYPES[study.design.type].defaults(levels_per_factor(study))
    if "response_surface" not in models:
        problems.add(
            where,
            "optimize needs response surfaces",
            "analysis.models with response_surface (ccd, box_behnken, lhs, full_factorial)",
        )
    seen: set[str] = set()
    for index, spec in enumerate(optimize.goals):
        at = (*where, "goals", index)
        if spec.response not in study.responses or spec.response in seen:
            problems.add(
                (*at, "response"),
                "unknown response" if spec.response not in seen else "response listed twice",
                "one of the study's responses, once: " + ", ".join(study.responses),
                spec.response,
            )
        seen.add(spec.response)
        try:
            Goal(spec.response, spec.goal, spec.low, spec.high, spec.target, spec.weight)
        except InputError as error:
            problems.add((*at, error.field or ""), error.message, error.allowed or "", error.value)


def _check_execution(study: Study, problems: _Problems) -> None:
    execution = study.execution
    if execution.scheduler is not None and execution.backend != "dask":
        problems.add(
            ("execution", "scheduler"),
            f"a scheduler address needs backend dask (backend is {execution.backend})",
            "backend: dask, or no scheduler",
            execution.scheduler,
        )


def _check_reference(study: Study, problems: _Problems) -> None:
    if study.reference != REFERENCE_NAME:
        return
    names = [f.name for f in study.factors]
    if sorted(names) != sorted(FACTORS) or study.design.type != "full_factorial_2level":
        problems.add(
            ("reference",),
            f"{REFERENCE_NAME} is a 2^4 full factorial in factors {', '.join(FACTORS)}",
            f"design full_factorial_2level with factors {', '.join(FACTORS)}",
            study.reference,
        )
    if TABLE3_RESPONSE not in study.responses:
        problems.add(
            ("responses",),
            f"{REFERENCE_NAME}'s response is {TABLE3_RESPONSE}",
            f"responses including {TABLE3_RESPONSE}",
        )


def levels_per_factor(study: Study) -> list[int]:
    """Number of levels of each factor (2 for a low/high factor)."""
    return [len(f.levels or (0, 1)) for f in study.factors]


def design_points(study: Study, options: Any) -> int | None:
    """Points of the study's design from its type and options alone (nothing is built).

    None when only the builder can tell (a resolution the tables do not hold: the builder
    then refuses it at once). Matches the builders of :mod:`panto_doe.doe.designs`
    (tests/study/test_design_size.py).
    """
    return DESIGN_TYPES[study.design.type].points(levels_per_factor(study), options)


def _check_size(study: Study, options: Any, problems: _Problems) -> None:
    points = design_points(study, options)
    if points is None:
        return
    runs = points * speed_count(study)
    if runs > MAX_RUNS:
        problems.add(
            ("design",),
            f"the study asks for {runs} runs ({points} design points × "
            f"{speed_count(study)} speed(s))",
            f"at most {MAX_RUNS} runs per study",
        )


def check_study(
    study: Study,
    source: YamlSource,
    options: Any,
    parameters: Callable[[], Any],
    metric_names: Collection[str],
) -> None:
    """Check ``study`` beyond its schema; raise one InputError listing every problem.

    Parameters
    ----------
    study : Study
        The schema-valid study.
    source : YamlSource
        Its YAML source (for lines).
    options : StrictModel
        The validated design options.
    parameters : callable
        Returns the study's parameter set (``to_dict``, ``with_overrides``); called after the
        checks that need no model, so that a file with several problems reports them all.
    metric_names : collection of str
        Names of the responses the model returns.
    """
    problems = _Problems(source)
    speed_factor = any(f.path in RUN_FACTOR_PATHS for f in study.factors)
    _check_run(study, speed_factor, problems)
    _check_factor_levels(study, problems)
    _check_design(study, options, problems)
    _check_size(study, options, problems)
    _check_responses(study, metric_names, problems)
    _check_analysis(study, problems)
    _check_optimize(study, problems)
    _check_execution(study, problems)
    _check_reference(study, problems)
    problems.raise_any()
    _check_paths(study, parameters(), problems)
    problems.raise_any()
