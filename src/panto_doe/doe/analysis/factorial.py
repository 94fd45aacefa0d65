"""Analysis of a two-level design: factor coding, effects, Lenth, ANOVA and verdicts, and
the tables they give (aliases, coded coefficients, estimable pairs); the files and plots
are written by :mod:`.factorial_files`.

Factors may be given in coded units (−1/+1, 0 for centre points) or in natural units (two
distinct values per factor, mapped low → −1, high → +1; a third value exactly at the
midpoint is accepted for centre runs, where every factor is at its midpoint).

References
----------
Lenth, R. V. (1989). *Technometrics* 31(4), 469–473.
Montgomery, D. C. (2013). *Design and Analysis of Experiments*, 8th ed., Wiley, Chapter 6.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from panto_doe.doe.analysis.anova import AnovaResult, Pooling, factorial_anova
from panto_doe.doe.analysis.lenth import LenthResult, lenth
from panto_doe.doe.analysis.two_level_effects import EffectsResult, factorial_effects
from panto_doe.doe.analysis.verdict import Verdicts, short_aliases, term_verdicts
from panto_doe.doe.designs.words import defining_relation, resolution, signed_name
from panto_doe.errors import InputError

CODED_VALUES = (-1.0, 0.0, 1.0)
MIN_RUNS = 4
"""At least 4 runs with a response: 3 effects are the minimum for Lenth's PSE."""


@dataclass(frozen=True)
class FactorialAnalysis:
    """Effects, Lenth statistics and ANOVA of one response of a two-level design."""

    effects: EffectsResult
    lenth: LenthResult
    anova: AnovaResult
    coding: dict[str, dict[str, float | bool | list[str]]] = field(default_factory=dict)
    source: str | None = None
    alpha: float = 0.05

    def verdicts(self, unit: str | None = None) -> Verdicts:
        """One verdict per term and the rule that gave it (:func:`.verdict.term_verdicts`)."""
        return term_verdicts(self.effects, self.lenth, self.anova, alpha=self.alpha, unit=unit)

    def effects_table(self) -> pd.DataFrame:
        """Effects with Lenth significance flags (``active_me``, ``active_sme``)."""
        table = self.effects.table.copy()
        table["active_me"] = table["abs_effect"] > self.lenth.me
        table["active_sme"] = table["abs_effect"] > self.lenth.sme
        return table


def _text_levels(
    data: pd.DataFrame, name: str, source: str | None, order: tuple[str, str] | None = None
) -> tuple[str, str] | None:
    """The two text levels of a categorical factor column, (low, high): ``order`` when given
    (it must name the column's two levels), else alphabetical; None for a column with any
    number in it (numbers mixed with text are refused by the numeric check, naming the
    line); any other count of text levels is refused."""
    if name not in data or pd.api.types.is_numeric_dtype(data[name]):
        return _no_text_levels(name, order, source)
    given = data[name].dropna()
    if given.empty or pd.to_numeric(given, errors="coerce").notna().any():
        return _no_text_levels(name, order, source)
    if len(given) < len(data):
        raise InputError(
            "empty factor setting",
            file=source,
            line=int(np.flatnonzero(data[name].isna())[0]) + 2,
            field=name,
            allowed="a level in every row",
        )
    levels = sorted({str(v).strip() for v in given})
    if len(levels) != 2:
        raise _level_count_error(
            name, levels, source, "two text levels (e.g. new, worn) or numbers"
        )
    if order is None:
        return levels[0], levels[1]
    if sorted(order) != levels:
        raise InputError(
            f"the levels given for {name} are not the column's two levels",
            file=source,
            field=f"levels of {name}",
            value=",".join(order),
            allowed="LOW,HIGH, the column's levels in either order: " + ",".join(levels),
        )
    return order


def _no_text_levels(name: str, order: tuple[str, str] | None, source: str | None) -> None:
    """A numeric column: refuse an order of text levels given for it."""
    if order is not None:
        raise InputError(
            f"{name} is numeric: its low level is the smaller number",
            file=source,
            field=f"levels of {name}",
            value=",".join(order),
            allowed="levels only for a column of two text levels",
        )


def _level_count_error(name: str, levels: list, source: str | None, allowed: str) -> InputError:
    """A factor column with another count of levels than a two-level analysis takes."""
    return InputError(
        f"a two-level analysis needs exactly two levels per factor, found {len(levels)}",
        file=source,
        field=name,
        value=levels[:6],
        allowed=allowed,
    )


def _numeric_column(data: pd.DataFrame, name: str, source: str | None) -> pd.Series:
    if name not in data:
        raise InputError(
            "missing column", file=source, field=name, allowed=", ".join(map(str, data.columns))
        )
    values = pd.to_numeric(data[name], errors="coerce")
    bad = data[name][values.isna() & data[name].notna()]
    if not bad.empty:
        raise InputError(
            "non-numeric value",
            file=source,
            line=int(bad.index[0]) + 2,
            field=name,
            value=bad.iloc[0],
            allowed="numbers",
        )
    return values.astype(float)


def code_two_level(
    data: pd.DataFrame,
    factors: Sequence[str],
    *,
    coded: bool | None = None,
    source: str | None = None,
    natural_levels: Mapping[str, tuple[float, float]] | None = None,
    text_levels: Mapping[str, tuple[str, str]] | None = None,
) -> tuple[pd.DataFrame, dict[str, dict[str, float | bool | list[str]]]]:
    """Return a copy of ``data`` with the factor columns coded −1/0/+1, and the coding used.

    Parameters
    ----------
    coded
        True: the columns are already coded; False: natural units (two levels mapped to
        ±1); None: decide per factor (values within {−1, 0, 1} count as coded).
    natural_levels
        The natural values of −1 and +1 per factor, when the columns come coded from the
        design that knows them (implies ``coded=True``). The coding of a factor is
        ``{"coded_input", "low", "high"}``, ``coded_input`` true when its natural levels
        are unknown; a column of two text levels is coded with ``"levels"``: the two texts.
    text_levels
        (low, high) of a factor column of two text levels; a text factor not named here
        takes alphabetical order (the first is −1).
    """
    if natural_levels is not None:
        coded = True
    if not factors:
        raise InputError("no factors given", file=source, field="factors", value=[])
    out = data.copy()
    coding: dict[str, dict[str, float | bool | list[str]]] = {}
    order = dict(text_levels or {})
    unknown = sorted(set(order) - set(factors))
    if unknown:
        raise InputError(
            "levels given for a column that is not a factor",
            file=source,
            field="levels",
            value=unknown[0],
            allowed="one of the factors: " + ", ".join(factors),
        )
    for name in factors:
        text = _text_levels(data, name, source, order.get(name))
        if text is not None:  # two text levels (low, high): the first is −1
            out[name] = np.where(data[name].astype(str).str.strip() == text[0], -1.0, 1.0)
            coding[name] = {"coded_input": False, "low": -1.0, "high": 1.0, "levels": list(text)}
            continue
        values = _numeric_column(data, name, source)
        if values.isna().any():
            row = int(np.flatnonzero(values.isna())[0])
            raise InputError(
                "empty factor setting",
                file=source,
                line=row + 2,
                field=name,
                value="NaN",
                allowed="a number in every row",
            )
        levels = sorted(set(values.tolist()))
        is_coded = set(levels) <= set(CODED_VALUES) and {-1.0, 1.0} <= set(levels)
        if coded is True and not is_coded:
            raise InputError(
                "coded factor column holds other values than -1, 0, +1",
                file=source,
                field=name,
                value=levels[:5],
                allowed="-1, +1 (0 for centre points)",
            )
        if is_coded and natural_levels is not None:
            low, high = natural_levels[name]
            coding[name] = {"coded_input": False, "low": low, "high": high}
            continue
        if is_coded and coded is not False:
            coding[name] = {"coded_input": True, "low": -1.0, "high": 1.0}
            continue
        low, high = levels[0], levels[-1]
        middle = (low + high) / 2.0
        if len(levels) == 2 or (len(levels) == 3 and math.isclose(levels[1], middle)):
            out[name] = np.where(values == low, -1.0, np.where(values == high, 1.0, 0.0))
            coding[name] = {"coded_input": False, "low": low, "high": high}
            continue
        raise _level_count_error(
            name, levels, source, "two distinct values (plus the midpoint for centre runs)"
        )
    centre_rows = (out[list(factors)] == 0.0).any(axis=1) & ~(out[list(factors)] == 0.0).all(axis=1)
    if centre_rows.any():
        row = int(np.flatnonzero(centre_rows)[0])
        raise InputError(
            "a midpoint level outside a centre run (all factors at their midpoint)",
            file=source,
            line=row + 2,
            field=",".join(factors),
            value=data.iloc[row][list(factors)].tolist(),
            allowed="low/high levels, or the midpoint of every factor together",
        )
    return out, coding


def _check_names(factors: list[str], response: str, source: str | None) -> None:
    """Factor names distinct and none of them the response."""
    repeated = sorted({name for name in factors if factors.count(name) > 1})
    if repeated:
        raise InputError(
            "a factor is named twice",
            file=source,
            field="factors",
            value=",".join(repeated),
            allowed="distinct column names",
        )
    if response in factors:
        raise InputError(
            "the response is also a factor",
            file=source,
            field="factors",
            value=response,
            allowed="factor columns other than the response",
        )


def analyze_factorial(
    data: pd.DataFrame,
    factors: Sequence[str],
    response: str,
    *,
    pooling: Pooling = "auto",
    pool_order: int = 3,
    alpha: float = 0.05,
    typ: int = 2,
    max_order: int | None = None,
    coded: bool | None = None,
    expected_ids: Sequence[object] | None = None,
    source: str | None = None,
    natural_levels: Mapping[str, tuple[float, float]] | None = None,
    text_levels: Mapping[str, tuple[str, str]] | None = None,
) -> FactorialAnalysis:
    """Effects, Lenth's PSE/ME/SME and ANOVA of a two-level design given as a DataFrame.

    Parameters are those of :func:`analyze_table` (``data`` instead of a file), of
    :func:`~panto_doe.doe.analysis.anova.factorial_anova` and ``natural_levels`` and
    ``text_levels`` of :func:`code_two_level`.
    """
    factors = list(factors)
    _check_names(factors, response, source)
    coded_data, coding = code_two_level(
        data,
        factors,
        coded=coded,
        source=source,
        natural_levels=natural_levels,
        text_levels=text_levels,
    )
    y = _numeric_column(coded_data, response, source)
    coded_data[response] = y
    n_used = int(np.isfinite(y).sum())
    if n_used < max(MIN_RUNS, len(factors) + 1):
        raise InputError(
            "too few runs with a response for a two-level analysis",
            file=source,
            field=response,
            value=n_used,
            allowed=f">= {max(MIN_RUNS, len(factors) + 1)} runs",
        )
    effects = factorial_effects(
        coded_data,
        factors,
        response,
        max_order=max_order,
        expected_ids=expected_ids,
        source=source,
    )
    stats = lenth(effects.table["effect"].to_numpy(), alpha=alpha)
    anova = factorial_anova(
        effects, pooling=pooling, pool_order=pool_order, lenth_alpha=alpha, typ=typ
    )
    return FactorialAnalysis(effects, stats, anova, coding, source, alpha)


def design_words(effects: EffectsResult) -> dict[str, object]:
    """Resolution and defining relation of the runs used (empty for a full factorial or
    when centre points make the matrix other than ±1)."""
    matrix = effects.data[list(effects.factors)].to_numpy(dtype=float)
    if not np.all(np.isin(matrix, (-1.0, 1.0))) or len(effects.factors) > 15:
        return {}
    words = defining_relation(matrix)
    if not words:
        return {}
    names = list(effects.factors)
    res = resolution(words)
    roman = {2: "II", 3: "III", 4: "IV", 5: "V", 6: "VI", 7: "VII", 8: "VIII"}
    return {
        "resolution": res,
        "resolution_roman": roman.get(res, str(res)) if res else None,
        "defining_relation": "I = " + " = ".join(signed_name(s, w, names) for s, w in words),
    }


def alias_table(effects: EffectsResult, max_order: int | None = 3) -> pd.DataFrame:
    """One row per estimated contrast with aliases: the chain to ``max_order``-factor words
    (Minitab's default) and the complete chain."""
    rows = []
    for term, aliases in zip(effects.table["term"], effects.table["aliases"], strict=True):
        if not aliases:
            continue
        full = " ".join(a.replace("+", "+ ").replace("-", "- ") for a in aliases.split("; "))
        rows.append(
            {
                "term": term,
                "chain": f"{term} "
                + " ".join(
                    a.replace("+", "+ ").replace("-", "- ")
                    for a in short_aliases(aliases, max_order).split("; ")
                    if not a.startswith("(")
                ),
                "longer_words_left_out": sum(
                    len(a.lstrip("+-").split(":")) > (max_order or 99) for a in aliases.split("; ")
                ),
                "full_chain": f"{term} {full}",
            }
        )
    return pd.DataFrame(rows, columns=["term", "chain", "longer_words_left_out", "full_chain"])


def estimable_pairs(effects: EffectsResult) -> tuple[list[tuple[str, str]], dict]:
    """The two-factor interactions the design estimates (one per alias chain) and a panel
    title for each naming its two-factor aliases (``C:K = F:S = -P:m_c``)."""
    pairs, titles = [], {}
    for term, aliases in zip(effects.table["term"], effects.table["aliases"], strict=True):
        parts = term.split(":")
        if len(parts) != 2:
            continue
        pair = (parts[0], parts[1])
        pairs.append(pair)
        two = [a.lstrip("+") for a in aliases.split("; ") if a and a.count(":") == 1]
        titles[pair] = " = ".join([term, *two]) if two else term
    return pairs, titles


def coded_coefficients(anova: AnovaResult) -> pd.DataFrame:
    """The ANOVA model's coefficients in coded units (±1), as Minitab's "Coded
    Coefficients": term, effect (2 × coefficient; none for the constant), coefficient, its
    standard error from the model's error term, t and p. Pooled terms are not in it."""
    table = anova.coefficients.copy()
    if table.empty:  # no model fitted (too few runs for an ANOVA)
        return pd.DataFrame(columns=["term", "effect", "coefficient", "std_err", "t", "p"])
    effect = 2.0 * table["coefficient"].where(table["term"] != "Intercept")
    table.insert(1, "effect", effect)
    table["term"] = table["term"].replace({"Intercept": "Constant"})
    return table
