"""ANOVA of two-level factorial models via statsmodels, with stated pooling rules.

An unreplicated 2^k fitted with all its terms has no residual degrees of freedom
(statsmodels then gives infinite standard errors and ``anova_lm`` raises). The error term
must come from somewhere, and the rule is reported with the result:

* ``"none"``: no pooling (needs replicates or centre points: df_resid > 0);
* ``"order"``: interactions of ``pool_order`` or more factors are pooled into error
  (default 3: three-factor and higher interactions);
* ``"lenth"``: effect sparsity — terms not active at Lenth's margin of error (ME) are
  pooled, keeping active terms and the lower-order terms they contain (hierarchy); when no
  term is active, the main effects are kept (an ANOVA of nothing against everything says
  nothing);
* ``"auto"``: ``"none"`` when the full model leaves residual df, else ``"lenth"``.

Sums of squares are Type II by default (each term adjusted for all terms not containing
it) or Type III (adjusted for all others); they agree for complete orthogonal designs and
differ when runs are lost. When runs are replicated, the residual is split into lack of fit
and pure error.

Fit statistics: R², adjusted R², and predicted R² = 1 − PRESS / SS_total with
PRESS = Σ (e_i / (1 − h_ii))² (NaN when a run has leverage 1).

References
----------
Montgomery, D. C. (2013). *Design and Analysis of Experiments*, 8th ed., Wiley,
Sections 6.5 (unreplicated 2^k, pooling), 10.6 (PRESS), 11.2 (lack of fit).
Lenth, R. V. (1989). *Technometrics* 31(4), 469–473.
Langsrud, Ø. (2003). ANOVA for unbalanced data: use Type II instead of Type III sums of
squares. *Statistics and Computing* 13, 163–167.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
import pandas as pd
import statsmodels.formula.api as smf
from statsmodels.stats.anova import anova_lm

from panto_doe.doe.analysis.lenth import LenthResult, lenth
from panto_doe.doe.analysis.terms import term_factors, term_order
from panto_doe.doe.analysis.two_level_effects import EffectsResult
from panto_doe.errors import InputError

Pooling = Literal["auto", "none", "order", "lenth"]
POOLINGS = ("auto", "none", "order", "lenth")
ANOVA_COLUMNS = ["term", "df", "sum_sq", "mean_sq", "F", "p"]


@dataclass(frozen=True)
class AnovaResult:
    """ANOVA table, pooling rule and fit statistics of a fitted model.

    ``table`` has columns term, df, sum_sq, mean_sq, F, p, with rows for the model terms,
    ``Residual`` and, when runs are replicated, ``Lack of fit`` and ``Pure error``;
    ``ss_total`` and ``df_total`` are the corrected total (Σ (y − ȳ)², n − 1), the table's
    Total row (its terms add up to it when the design is orthogonal and no run is lost).
    """

    table: pd.DataFrame
    model_terms: list[str]
    pooled_terms: list[str]
    pooling_rule: str
    typ: int
    r2: float
    adj_r2: float
    pred_r2: float
    press: float
    df_resid: float
    fitted: np.ndarray
    residuals: np.ndarray
    coefficients: pd.DataFrame
    ss_total: float = float("nan")
    df_total: float = float("nan")

    def summary(self) -> dict[str, object]:
        """Fit statistics and pooling rule as a plain dictionary."""
        return {
            "pooling_rule": self.pooling_rule,
            "pooled_terms": self.pooled_terms,
            "model_terms": self.model_terms,
            "anova_type": self.typ,
            "r2": self.r2,
            "adj_r2": self.adj_r2,
            "pred_r2": self.pred_r2,
            "press": self.press,
            "df_resid": self.df_resid,
            "ss_total": self.ss_total,
            "df_total": self.df_total,
        }


def safe_formula_term(term: str, safe: dict[str, str]) -> str:
    """Formula text of a term with factor names replaced by safe identifiers."""
    if term.endswith("^2"):
        return f"I({safe[term[:-2]]} ** 2)"
    return ":".join(safe[n] for n in term.split(":"))


def fit_ols(
    data: pd.DataFrame, factors: Sequence[str], response: str, terms: Sequence[str], typ: int = 2
) -> AnovaResult:
    """Least-squares fit of ``terms`` and its ANOVA (no pooling decisions here)."""
    if typ not in (2, 3):
        raise InputError("ANOVA type must be 2 or 3", field="typ", value=typ, allowed="2, 3")
    safe = {name: f"x{i}" for i, name in enumerate(factors)}
    frame = pd.DataFrame({safe[n]: data[n].to_numpy(dtype=float) for n in factors})
    frame["y"] = data[response].to_numpy(dtype=float)
    formula_terms = {safe_formula_term(t, safe): t for t in terms}
    formula = "y ~ " + (" + ".join(formula_terms) if terms else "1")
    fit = smf.ols(formula, data=frame).fit()
    if fit.df_resid < 0.5:
        raise InputError(
            "the model leaves no residual degrees of freedom",
            field="pooling",
            value=list(terms),
            allowed="pool terms ('order' or 'lenth') or replicate runs",
        )
    rows = []
    if terms:
        raw = anova_lm(fit, typ=typ)
        for name, row in raw.iterrows():
            if name in ("Intercept", "Residual"):
                continue
            rows.append(
                [
                    formula_terms[name],
                    row["df"],
                    row["sum_sq"],
                    row["sum_sq"] / row["df"],
                    row["F"],
                    row["PR(>F)"],
                ]
            )
    mse = fit.ssr / fit.df_resid
    rows.append(["Residual", fit.df_resid, fit.ssr, mse, np.nan, np.nan])
    rows += lack_of_fit_rows(frame[list(safe.values())], frame["y"], fit.ssr, fit.df_resid)
    table = pd.DataFrame(rows, columns=ANOVA_COLUMNS)
    hat = fit.get_influence().hat_matrix_diag
    total = float(np.sum((frame["y"] - frame["y"].mean()) ** 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        press = float(np.sum((fit.resid / (1.0 - hat)) ** 2)) if np.all(hat < 1 - 1e-10) else np.nan
    coefficients = pd.DataFrame(
        {
            "term": ["Intercept", *[formula_terms[n] for n in fit.params.index[1:]]],
            "coefficient": fit.params.to_numpy(),
            "std_err": fit.bse.to_numpy(),
            "t": fit.tvalues.to_numpy(),
            "p": fit.pvalues.to_numpy(),
        }
    )
    return AnovaResult(
        table=table,
        model_terms=list(terms),
        pooled_terms=[],
        pooling_rule="none",
        typ=typ,
        r2=float(fit.rsquared) if terms else 0.0,
        adj_r2=float(fit.rsquared_adj) if terms else 0.0,
        pred_r2=1.0 - press / total if np.isfinite(press) and total > 0 else np.nan,
        press=press,
        df_resid=float(fit.df_resid),
        fitted=fit.fittedvalues.to_numpy(),
        residuals=fit.resid.to_numpy(),
        coefficients=coefficients,
        ss_total=total,
        df_total=float(len(frame) - 1),
    )


def lack_of_fit_rows(
    x: pd.DataFrame, y: pd.Series, ss_resid: float, df_resid: float
) -> list[list[float | str]]:
    """``Lack of fit`` and ``Pure error`` rows when some factor settings are replicated."""
    from scipy import stats  # deferred: scipy.stats is slow to import

    groups = y.groupby([x[c] for c in x.columns])
    ss_pe = float(groups.apply(lambda g: np.sum((g - g.mean()) ** 2)).sum())
    df_pe = float(len(y) - groups.ngroups)
    df_lof = df_resid - df_pe
    if df_pe < 1 or df_lof < 1:
        return []
    ss_lof = max(ss_resid - ss_pe, 0.0)
    ms_lof, ms_pe = ss_lof / df_lof, ss_pe / df_pe
    f = ms_lof / ms_pe if ms_pe > 0 else np.inf
    p = float(stats.f.sf(f, df_lof, df_pe)) if np.isfinite(f) else 0.0
    return [
        ["Lack of fit", df_lof, ss_lof, ms_lof, f, p],
        ["Pure error", df_pe, ss_pe, ms_pe, np.nan, np.nan],
    ]


def with_hierarchy(terms: Sequence[str], candidates: Sequence[str]) -> list[str]:
    """``terms`` plus every candidate whose factors are a subset of a term's (in order)."""
    wanted = {frozenset(term_factors(t)) for t in terms}
    return [c for c in candidates if any(frozenset(term_factors(c)) <= w for w in wanted)]


def factorial_anova(
    effects: EffectsResult,
    *,
    pooling: Pooling = "auto",
    pool_order: int = 3,
    lenth_alpha: float = 0.05,
    typ: int = 2,
) -> AnovaResult:
    """ANOVA of a two-level design with an explicit, reported pooling rule.

    Parameters
    ----------
    effects
        Result of :func:`~panto_doe.doe.analysis.two_level_effects.factorial_effects`.
    pooling
        ``"auto"``, ``"none"``, ``"order"`` or ``"lenth"`` (see the module docstring).
    pool_order
        Smallest interaction order pooled by ``"order"``.
    lenth_alpha
        Level of Lenth's ME for ``"lenth"``.
    typ
        Type of sums of squares (2 or 3).
    """
    if pooling not in POOLINGS:
        raise InputError(
            "unknown pooling rule", field="pooling", value=pooling, allowed=", ".join(POOLINGS)
        )
    terms = effects.terms
    n = len(effects.data)
    saturated = n - 1 - len(terms) < 1
    if pooling == "auto":
        pooling = "lenth" if saturated else "none"
    if pooling == "none":
        kept, rule = (
            terms,
            "none: error from residual degrees of freedom (replicates or centre points)",
        )
    elif pooling == "order":
        if pool_order < 2:
            raise InputError("pool_order must be >= 2", field="pool_order", value=pool_order)
        kept = [t for t in terms if term_order(t) < pool_order]
        rule = f"order: interactions of order >= {pool_order} pooled into error"
    else:
        result: LenthResult = lenth(effects.table["effect"].to_numpy(), alpha=lenth_alpha)
        active = effects.table.loc[effects.table["abs_effect"] > result.me, "term"].tolist()
        kept = with_hierarchy(active, terms)
        rule = (
            f"lenth: terms with |effect| <= ME = {result.me:.6g} (alpha = {lenth_alpha}) pooled "
            "into error; active terms and the lower-order terms they contain kept"
        )
        mains = [t for t in terms if term_order(t) == 1]
        if not kept and n - 1 - len(mains) >= 1:
            kept = mains
            rule += (
                "; no term is beyond ME, so the ANOVA shown is of the main effects with every "
                "interaction pooled"
            )
    fitted = fit_ols(effects.data, effects.factors, effects.response, kept, typ)
    pooled = [t for t in terms if t not in kept]
    return replace(fitted, pooled_terms=pooled, pooling_rule=rule)
