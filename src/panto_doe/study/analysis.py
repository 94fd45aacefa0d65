"""The analysis stage of a study: the run table → effects, ANOVA, response surfaces,
sensitivity, Sobol' indices and Morris screening.

Two-level designs go through :func:`panto_doe.doe.analysis.analyze_factorial` on the coded
design (effects, Lenth, ANOVA with the study's pooling rule, plots). Response surfaces (CCD,
Box–Behnken, LHS) and LHS sensitivity indices are fitted with :mod:`panto_doe.doe.analysis`
and written here as ``response_surface_*.csv``, ``response_surface.json``, contour plots and
``sensitivity.csv``; so are the Sobol' and Morris analyses of SALib samples
(:data:`panto_doe.doe.analysis.SAMPLE_ANALYSES`, with the problem stored in the design).
"""

from __future__ import annotations

import functools
import itertools
import operator
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from panto_doe.doe.designs.design import RUN_ORDER
from panto_doe.doe.designs.registry import DESIGN_TYPES, SAMPLE_ANALYSIS_NAMES
from panto_doe.errors import InputError
from panto_doe.forked import map_forked
from panto_doe.io import atomic_write_text, write_json
from panto_doe.results_folder import ANALYSIS_ERRORS_FILE, RUNS_FILE, analysis_dir
from panto_doe.study.binding import DesignTable
from panto_doe.study.checks import levels_per_factor
from panto_doe.study.loading import LoadedStudy
from panto_doe.study.table3 import compares_with_table3, write_table3

#: Figures still to draw: each call draws and writes one and returns its paths.
Figures = list[Callable[[], list[Path]]]


def analyses_of(loaded: LoadedStudy) -> list[str]:
    """The analyses to run: as the study lists them, else the defaults of its design."""
    study = loaded.study
    if study.analysis.models is not None:
        return list(study.analysis.models)
    return list(DESIGN_TYPES[study.design.type].defaults(levels_per_factor(study)))


def response_unit(response: str) -> str | None:
    """Unit of a response from its name (``sum_std_N`` → N, ``total.loss_share`` → None)."""
    for suffix, unit in (("_N", "N"), ("_m", "m"), ("_s", "s")):
        if response.endswith(suffix):
            return unit
    return None


def factor_units(loaded: LoadedStudy) -> dict[str, str]:
    """Unit of each factor, as the study gives it."""
    return {f.name: f.unit for f in loaded.study.factors if f.unit}


def _natural_levels(table: DesignTable, names: list[str]) -> dict[str, tuple[float, float]]:
    """The natural values the design gave to −1 and +1 of each factor."""
    levels = {}
    for name in names:
        coded, natural = table.coded[name].to_numpy(), table.natural[name].to_numpy()
        levels[name] = (float(natural[coded == -1.0][0]), float(natural[coded == 1.0][0]))
    return levels


def _factorial(
    loaded: LoadedStudy,
    runs: pd.DataFrame,
    table: DesignTable,
    response: str,
    folder: Path,
    source: str,
    figures: Figures,
) -> pd.DataFrame:
    """Effects, Lenth and ANOVA of ``response`` on the coded design; the effects table. Its
    figures are added to ``figures``, to be drawn later."""
    # deferred: doe.analysis loads statsmodels, scipy.stats and matplotlib
    from panto_doe.doe.analysis import analyze_factorial, write_analysis
    from panto_doe.doe.analysis.factorial_files import figure_jobs

    names = [f.name for f in loaded.study.factors]
    coded = table.coded[["run_id", "std_order", *names]]  # type: ignore[index]  # factorial
    answered = ["run_id", *(c for c in (response,) if c in runs.columns)]  # none: all failed
    data = coded.merge(runs[answered], on="run_id", how="left")
    pooling = loaded.study.analysis.pooling
    result = analyze_factorial(
        data,
        names,
        response,
        pooling=pooling.rule,
        pool_order=pooling.order,
        natural_levels=_natural_levels(table, names),
        source=source,
    )
    units, unit = factor_units(loaded), response_unit(response)
    write_analysis(result, folder, plots=False, units=units, response_unit=unit)
    figures += figure_jobs(result, folder, units=units, response_unit=unit)
    return result.effects_table()


def _response_surface(
    loaded: LoadedStudy, runs: pd.DataFrame, response: str, folder: Path, figures: Figures
) -> None:
    """The fitted surface of ``response``, its canonical analysis and ridge; its contour
    and residual figures added to ``figures``."""
    # deferred: doe.analysis loads statsmodels, scipy.stats and matplotlib
    from panto_doe.doe.plots import PlotLabels, contour_plot, residual_plots
    from panto_doe.study.optimize import surfaces_of, write_ridge

    factors = [f.name for f in loaded.study.factors]
    surface = surfaces_of(loaded, runs, [response])[response]
    finite = np.isfinite(pd.to_numeric(runs[response], errors="coerce"))
    ok = runs.loc[finite, factors]
    runs_coded = surface.to_coded(ok.to_numpy(dtype=float))
    canonical = surface.canonical(runs_coded)
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(
        folder / "response_surface_coefficients.csv",
        surface.anova.coefficients.to_csv(index=False),
    )
    atomic_write_text(
        folder / "response_surface_anova.csv", surface.anova.table.to_csv(index=False)
    )
    unit = response_unit(response)
    write_json(
        folder / "response_surface.json",
        {
            **surface.summary(),
            "response": response,
            "response_unit": unit,
            "units": factor_units(loaded),
            "canonical": canonical,
        },
    )
    labels = PlotLabels(units=factor_units(loaded), response_unit=unit)
    for a, b in itertools.combinations(factors, 2):
        stem = folder / f"contour_{a}_{b}"
        figures.append(
            functools.partial(
                contour_plot, surface, stem, pair=(a, b), labels=labels, runs_coded=runs_coded
            )
        )
    order = runs.loc[finite, RUN_ORDER].to_numpy(dtype=float) if RUN_ORDER in runs else None
    residuals = folder / "response_surface_residuals"
    figures.append(functools.partial(residual_plots, surface.anova, residuals, order, unit=unit))
    write_ridge(surface, canonical["region_radius_coded"], folder)


def _sensitivity(loaded: LoadedStudy, runs: pd.DataFrame, response: str, folder: Path) -> None:
    # deferred: doe.analysis loads statsmodels, scipy.stats and matplotlib
    from panto_doe.doe.analysis import lhs_sensitivity

    indices = lhs_sensitivity(runs, [f.name for f in loaded.study.factors], response)
    folder.mkdir(parents=True, exist_ok=True)
    table = indices.copy()
    table["r2_linear_fit"] = indices.attrs.get("r2", np.nan)
    atomic_write_text(folder / "sensitivity.csv", table.to_csv(index=False))


def sample_tables(
    model: str,
    data: pd.DataFrame,
    response: str,
    info: dict,
    seed: int,
    source: str | None = None,
) -> dict[str, pd.DataFrame]:
    """The tables of the SALib analysis ``model`` (sobol, morris) of ``response`` by file
    stem, from the design's ``info`` (the SALib problem it was drawn from) and its
    ``seed``."""
    # deferred: doe.analysis loads statsmodels, scipy.stats and matplotlib
    from panto_doe.doe.analysis import SAMPLE_ANALYSES

    return SAMPLE_ANALYSES[model](data, response, info, seed=seed, source=source)


def write_sample_tables(tables: dict[str, pd.DataFrame], folder: Path) -> None:
    """Write :func:`sample_tables` into ``folder`` (``sensitivity.csv``, and
    ``sensitivity_s2.csv`` with second order)."""
    folder.mkdir(parents=True, exist_ok=True)
    for stem, frame in tables.items():
        atomic_write_text(folder / f"{stem}.csv", frame.to_csv(index=False))
    if "sensitivity_s2" not in tables:  # a rerun without second order
        (folder / "sensitivity_s2.csv").unlink(missing_ok=True)


def _analyse_response(
    loaded: LoadedStudy,
    out_dir: Path,
    runs: pd.DataFrame,
    table: DesignTable,
    response: str,
    figures: Figures,
) -> tuple[pd.DataFrame | None, InputError | None]:
    """Write the analyses of one response into its folder (its figures added to
    ``figures``); return the effects table of a two-level analysis (None otherwise) and the
    InputError it raised (None: none)."""
    models = analyses_of(loaded)
    responses = list(loaded.study.responses)
    folder = analysis_dir(out_dir, response, responses)
    effects = None
    try:
        if "effects" in models or "anova" in models:
            source = str(out_dir / RUNS_FILE)
            effects = _factorial(loaded, runs, table, response, folder, source, figures)
        if "response_surface" in models:
            _response_surface(loaded, runs, response, folder, figures)
        if "sensitivity" in models:
            _sensitivity(loaded, runs, response, folder)
        for model in (m for m in models if m in SAMPLE_ANALYSIS_NAMES):
            seed = loaded.study.design.seed
            write_sample_tables(sample_tables(model, runs, response, table.info, seed), folder)
    except InputError as error:
        return effects, error
    return effects, None


def analyse(
    loaded: LoadedStudy,
    out_dir: Path,
    runs: pd.DataFrame,
    table: DesignTable,
    *,
    runs_failed: bool = False,
    workers: int = 1,
) -> list[str]:
    """Analyse the run table ``runs`` (as written to ``out_dir/runs.csv``) of the design
    ``table`` for every response of the study; two-level analyses use the coded design.

    The numbers and tables of every response come first (a small part of the stage's
    time), then all their figures (most of it) are drawn side by side on up to ``workers``
    forked processes (:func:`panto_doe.forked.map_forked`; each figure writes its own
    files): the same files as one after the other (``python benchmarks/bench_analysis.py``).

    When runs failed, an analysis that the lost runs make impossible is not an input error:
    its message is returned and written to ``analysis_errors.txt`` (shown in the report).
    Otherwise an analysis that does not fit the study raises InputError at its
    ``analysis`` block. A study reproducing the paper's Table 3 gets its comparison files
    (:mod:`panto_doe.study.table3`).
    """
    problems: list[str] = []
    models = analyses_of(loaded)
    study = loaded.study
    figures: Figures = []
    for response in list(study.responses) if models else []:
        effects, error = _analyse_response(loaded, out_dir, runs, table, response, figures)
        if effects is not None and compares_with_table3(study.reference, response):
            write_table3(out_dir, effects, runs)
        if error is None:
            continue
        if runs_failed:
            problems.append(f"analysis of {response}: {error}")
            continue
        # the runs are done and cached: name the study option to change, then rerun
        raise loaded.error(
            ("analysis",),
            f"the analysis of {response} failed ({error}); the runs are kept in "
            f"{out_dir / RUNS_FILE}",
            allowed="analysis models and pooling that fit the design",
        ) from None
    map_forked(operator.call, figures, workers)
    if "response_surface" in models and not problems:
        # deferred: study.optimize loads doe.analysis (statsmodels, scipy.stats)
        from panto_doe.study.optimize import write_desirability

        write_desirability(loaded, runs, out_dir)
    errors_file = out_dir / ANALYSIS_ERRORS_FILE
    if problems:
        atomic_write_text(errors_file, "\n".join(problems) + "\n")
    else:
        errors_file.unlink(missing_ok=True)
    return problems
