"""The files and plots of a two-level design's analysis (:mod:`.factorial` computes it).

``analyze_table`` is what ``panto-doe analyze TABLE.csv --factors A,B,C --response y
--out DIR`` calls; ``write_analysis`` writes the same files for a study. Factors may be
given in coded units (−1/+1, 0 for centre points) or in natural units (two distinct values
per factor; see :func:`~panto_doe.doe.analysis.factorial.code_two_level`).

Files written to ``out_dir`` (atomically):

* ``effects.csv``: term, order, effect, coefficient, abs_effect, aliases (words of up to
  ``max_alias_order`` factors, 3 by default as Minitab prints them, with the number of
  longer words left out), active_me, active_sme (Lenth flags);
* ``alias_structure.csv`` (fractional designs): term, the chain to 3-factor words, and the
  complete chain;
* ``lenth.json``: pse, me, sme, s0, df, alpha, m, t_me, t_sme, lost_runs, n_runs_used;
* ``anova.csv``: term, df, sum_sq, mean_sq, F, p;
* ``verdicts.csv`` and ``verdict.json``: one verdict per term, the rule that gave it, the
  reconciliation of Lenth and ANOVA in words (:mod:`.verdict`);
* ``summary.json``: pooling rule, fit statistics, coding of each factor, lost runs,
  resolution and defining relation of a fractional design;
* plots (PNG + SVG): ``half_normal``, ``pareto``, ``main_effects``, ``interactions`` (only
  estimable two-factor contrasts, titled with their aliases), ``residuals``; level axes in
  natural units when the table was in natural units.

Every JSON file is strict JSON: NaN and infinities are written as null.

References
----------
Lenth, R. V. (1989). *Technometrics* 31(4), 469–473.
Montgomery, D. C. (2013). *Design and Analysis of Experiments*, 8th ed., Wiley, Chapter 6.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from functools import partial
from pathlib import Path

import pandas as pd

from panto_doe.doe.analysis.anova import Pooling
from panto_doe.doe.analysis.factorial import (
    FactorialAnalysis,
    alias_table,
    analyze_factorial,
    coded_coefficients,
    design_words,
    estimable_pairs,
)
from panto_doe.doe.analysis.verdict import short_aliases
from panto_doe.doe.designs.design import RUN_ORDER
from panto_doe.doe.plots import (
    PlotLabels,
    half_normal_plot,
    interaction_plot,
    main_effects_plot,
    pareto_plot,
    residual_plots,
)
from panto_doe.errors import InputError
from panto_doe.io import atomic_write_text, json_default, write_json, write_table


def analyze_table(
    table_csv: str | Path,
    factors: Sequence[str],
    response: str,
    out_dir: str | Path,
    *,
    pooling: Pooling = "auto",
    coded: bool | None = None,
    pool_order: int = 3,
    alpha: float = 0.05,
    typ: int = 2,
    max_order: int | None = None,
    plots: bool = True,
    units: Mapping[str, str] | None = None,
    response_unit: str | None = None,
    text_levels: Mapping[str, tuple[str, str]] | None = None,
) -> FactorialAnalysis:
    """Analyse a two-level design stored as CSV and write the result files to ``out_dir``.

    Parameters
    ----------
    table_csv
        CSV with one row per run: factor columns, the response, optionally ``run_id`` or
        ``std_order`` (used to name failed runs). Empty/NaN responses are failed runs:
        they are reported and the effects come from the runs that exist.
    factors
        Factor column names.
    response
        Response column name.
    out_dir
        Output folder (created).
    pooling, pool_order
        Error term of the ANOVA (see :func:`~panto_doe.doe.analysis.anova.factorial_anova`).
    coded
        True / False / None (detect), see :func:`code_two_level`.
    alpha
        Level of Lenth's ME and SME.
    typ
        Type II or III sums of squares.
    max_order
        Highest interaction order estimated (default: all).
    plots
        Also draw the plots (PNG + SVG); False writes only the tables.
    units, response_unit
        Units of the factors and of the response, for the axis labels and the verdict.
    text_levels
        (low, high) of factors given as two text levels (default alphabetical), see
        :func:`code_two_level`.

    Raises
    ------
    InputError
        Missing file or column, non-numeric values, a factor with 1 or > 2 levels, empty
        factor settings, too few runs — naming the file, column, value and what is allowed.
    """
    source = str(table_csv)
    try:
        data = pd.read_csv(table_csv)
    except FileNotFoundError as error:
        raise InputError("table not found", file=source, allowed="an existing CSV file") from error
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as error:
        raise InputError(f"cannot read the table: {error}", file=source, allowed="CSV") from error
    result = analyze_factorial(
        data,
        factors,
        response,
        pooling=pooling,
        pool_order=pool_order,
        alpha=alpha,
        typ=typ,
        max_order=max_order,
        coded=coded,
        source=source,
        text_levels=text_levels,
    )
    write_analysis(result, out_dir, plots=plots, units=units, response_unit=response_unit)
    return result


def write_analysis(
    result: FactorialAnalysis,
    out_dir: str | Path,
    *,
    plots: bool = True,
    units: Mapping[str, str] | None = None,
    response_unit: str | None = None,
    max_alias_order: int | None = 3,
) -> list[Path]:
    """Write effects.csv, lenth.json, anova.csv, coefficients.csv (the ANOVA model's coded
    coefficients with SE, t and p), verdicts.csv, verdict.json, summary.json,
    alias_structure.csv (fractional designs) and the plots to ``out_dir``.

    ``units`` (factor → unit) and ``response_unit`` label the plots; ``max_alias_order``
    is the longest alias word in ``effects.csv`` (None: all).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    effects = result.effects
    lost = [json_default(i) if not isinstance(i, str) else i for i in effects.lost_runs]
    verdicts = result.verdicts(response_unit)
    effects_table = result.effects_table()
    effects_table["aliases"] = [short_aliases(a, max_alias_order) for a in effects_table["aliases"]]
    words = design_words(effects)
    written = [
        *write_table(out / "effects.csv", effects_table),
        write_json(
            out / "lenth.json",
            {**result.lenth.to_dict(), "n_runs_used": len(effects.data), "lost_runs": lost},
        ),
        *write_table(out / "anova.csv", result.anova.table),
        atomic_write_text(
            out / "coefficients.csv", coded_coefficients(result.anova).to_csv(index=False)
        ),
        *write_table(out / "verdicts.csv", verdicts.table),
        write_json(out / "verdict.json", {"response": effects.response, **verdicts.to_dict()}),
        write_json(
            out / "summary.json",
            {
                "source": result.source,
                "factors": list(effects.factors),
                "response": effects.response,
                "response_unit": response_unit,
                "units": dict(units or {}),
                "intercept": effects.intercept,
                "coding": result.coding,
                "lost_runs": lost,
                "dropped_terms": effects.dropped_terms,
                **words,
                **result.anova.summary(),
            },
        ),
    ]
    aliases = alias_table(effects, max_alias_order)
    if len(aliases):
        written.append(atomic_write_text(out / "alias_structure.csv", aliases.to_csv(index=False)))
    else:
        (out / "alias_structure.csv").unlink(missing_ok=True)
    if not plots:
        return written
    for job in figure_jobs(result, out, units=units, response_unit=response_unit):
        written += job()
    return written


def figure_jobs(
    result: FactorialAnalysis,
    out_dir: str | Path,
    *,
    units: Mapping[str, str] | None = None,
    response_unit: str | None = None,
) -> list[Callable[[], list[Path]]]:
    """The plots :func:`write_analysis` writes, as calls that each draw and write one figure
    (half-normal, Pareto, main effects, interactions when the design estimates any,
    residuals) and return its paths; independent of one another, so a caller may run them
    in any order or process."""
    out = Path(out_dir)
    effects = result.effects
    data = effects.data
    factors, response = list(effects.factors), effects.response
    natural = {
        name: (float(c["low"]), float(c["high"]))
        for name, c in result.coding.items()
        if not c.get("coded_input") and "levels" not in c
    }
    text = {n: tuple(c["levels"]) for n, c in result.coding.items() if "levels" in c}
    labels = PlotLabels(
        units=dict(units or {}), natural=natural, response_unit=response_unit, text_levels=text
    )
    pairs, titles = estimable_pairs(effects)
    term_labels = {
        t: (f"{t} = " + " = ".join(titles[tuple(t.split(":"))].split(" = ")[1:]))
        for t in effects.table["term"]
        if t.count(":") == 1 and " = " in titles.get(tuple(t.split(":")), "")
    }
    order = data[RUN_ORDER].to_numpy(dtype=float) if RUN_ORDER in data else None
    jobs = [
        partial(half_normal_plot, effects, result.lenth, out / "half_normal", labels=labels),
        partial(
            pareto_plot,
            effects,
            result.lenth,
            out / "pareto",
            labels=labels,
            term_labels=term_labels,
        ),
        partial(main_effects_plot, data, factors, response, out / "main_effects", labels=labels),
    ]
    if pairs:
        jobs.append(
            partial(
                interaction_plot,
                data,
                factors,
                response,
                out / "interactions",
                pairs=pairs,
                titles=titles,
                labels=labels,
            )
        )
    jobs.append(partial(residual_plots, result.anova, out / "residuals", order, unit=response_unit))
    return jobs
