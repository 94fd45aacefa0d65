"""One significance verdict per term of a two-level design, with the rule that produced it.

Lenth's margin of error and a pooled ANOVA can disagree on the same data; this module
decides which one gives the verdict, says why in words, and checks the pooled error:

* **Replicates or centre points** (the ANOVA's error has degrees of freedom of its own,
  pooling rule ``none``): the ANOVA against that error gives the verdict (p < α); lack of
  fit against pure error is reported when runs are replicated.
* **Pooled ANOVA** (rule ``order``: higher-order interactions pooled into error): used for
  the verdict only when the pooling check passes. The check refits each pooled term against
  the other pooled terms, F = SS_j / ((SS_E − SS_j) / (df_E − 1)), and flags the term when
  p < α / (number of pooled terms) (Bonferroni): such a term is not noise, it inflates or
  structures the error (residuals split by the sign of its column: bimodal).
* **Otherwise** (unreplicated and saturated, rule ``lenth``, or a failed pooling check):
  Lenth's ME and SME give the verdict. When ME is larger than the largest effect, effect
  sparsity fails: Lenth can call nothing active, which is not evidence that nothing matters.

Lenth's t of a term is |effect| / PSE; its p-value is 2 · P(T_d > t) with d = m / 3.

Minitab (Analyze Factorial Design, saturated model) draws the Pareto and normal plots with
Lenth's PSE and gives no p-values until terms are removed; JMP's Screening platform reports
Lenth's t with simulated p-values. panto_doe uses Lenth's t quantiles (d = m / 3) for ME and
SME as Lenth (1989) does, and uses a pooled ANOVA only after the pooling check.

References
----------
Lenth, R. V. (1989). *Technometrics* 31(4), 469–473.
Montgomery, D. C. (2013). *Design and Analysis of Experiments*, 8th ed., Wiley,
Sections 6.5 (pooling in unreplicated 2^k), 11.2 (lack of fit).
Daniel, C. (1959). *Technometrics* 1(4), 311–341.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from panto_doe.doe.analysis.anova import AnovaResult
from panto_doe.doe.analysis.lenth import LenthResult
from panto_doe.doe.analysis.terms import model_matrix
from panto_doe.doe.analysis.two_level_effects import EffectsResult

SOFTWARE_NOTE = (
    "Reference defaults: Minitab gives an unreplicated saturated 2^k no p-values and judges "
    "it with Lenth's PSE on the Pareto and normal plots; JMP's Screening platform uses Lenth's "
    "t with simulated p-values. panto_doe uses Lenth's t quantiles with d = m/3 (Lenth 1989) "
    "and a pooled ANOVA only when the pooled terms pass a check that they are noise."
)

VERDICT_COLUMNS = [
    "term",
    "aliases",
    "effect",
    "abs_effect",
    "contrast_ss",
    "ss_share",
    "lenth_t",
    "lenth_p",
    "lenth",
    "anova",
    "anova_p",
    "verdict",
]


@dataclass(frozen=True)
class Verdicts:
    """Per-term verdicts, the rule used and the reasons in words.

    Attributes
    ----------
    table
        One row per term (columns :data:`VERDICT_COLUMNS`), largest |effect| first.
    rule
        ``"lenth"``, ``"pooled anova"`` or ``"anova"`` (error with its own df).
    rule_text
        The rule in one sentence.
    sentences
        The reconciliation of Lenth and ANOVA, the sparsity and pooling checks, in words.
    sparsity_fails
        Lenth's ME exceeds the largest |effect|.
    flagged_pooled
        Pooled terms that failed the pooling check, with their F, p and share of the error.
    active
        Terms the verdict calls active.
    """

    table: pd.DataFrame
    rule: str
    rule_text: str
    sentences: list[str]
    sparsity_fails: bool
    flagged_pooled: list[dict[str, float | str]] = field(default_factory=list)
    active: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, object]:
        """Plain dictionary (for ``verdict.json``)."""
        return {
            "rule": self.rule,
            "rule_text": self.rule_text,
            "active": self.active,
            "sparsity_fails": self.sparsity_fails,
            "flagged_pooled_terms": self.flagged_pooled,
            "sentences": self.sentences,
            "software_note": SOFTWARE_NOTE,
        }


def _fmt(value: float, unit: str | None = None) -> str:
    return f"{value:.3g}" + (f" {unit}" if unit else "")


def _names(terms: list[str]) -> str:
    return ", ".join(terms) if terms else "none"


def pooling_check(
    effects: EffectsResult, anova: AnovaResult, alpha: float = 0.05
) -> list[dict[str, float | str]]:
    """Each pooled term tested against the other pooled terms (see the module docstring).

    Returns one dictionary per pooled term: ``term``, ``ss`` (its extra sum of squares),
    ``share`` (of the error sum of squares), ``F``, ``p``, ``flagged``.
    """
    from scipy import stats  # deferred: scipy.stats is slow to import

    pooled = list(anova.pooled_terms)
    if not pooled:
        return []
    data = effects.data
    coded = data[list(effects.factors)].astype(float)
    y = data[effects.response].to_numpy(dtype=float)

    def ssr(terms: list[str]) -> float:
        x = model_matrix(coded, terms).to_numpy()
        beta, *_ = np.linalg.lstsq(x, y, rcond=None)
        return float(np.sum((y - x @ beta) ** 2))

    ss_error = ssr(list(anova.model_terms))
    df_error = anova.df_resid
    rows: list[dict[str, float | str]] = []
    for term in pooled:
        ss = max(ss_error - ssr([*anova.model_terms, term]), 0.0)
        rest_df = df_error - 1
        if rest_df >= 1 and ss_error - ss > 1e-12 * max(ss_error, 1e-300):
            f = ss / ((ss_error - ss) / rest_df)
            p = float(stats.f.sf(f, 1, rest_df))
        else:
            f, p = math.inf if ss > 0 else math.nan, 0.0 if ss > 0 else math.nan
        share = ss / ss_error if ss_error > 0 else math.nan
        flagged = bool(np.isfinite(p) and p < alpha / len(pooled))
        rows.append({"term": term, "ss": ss, "share": share, "F": f, "p": p, "flagged": flagged})
    return rows


def _lenth_label(abs_effect: float, lenth: LenthResult) -> str:
    if abs_effect > lenth.sme:
        return "active (beyond SME)"
    if abs_effect > lenth.me:
        return "active (beyond ME)"
    return "not shown active"


@dataclass(frozen=True)
class VerdictDecision:
    """What the decision rule found for one response (no table, no words).

    Attributes
    ----------
    terms
        The effects table, largest |effect| first.
    anova
        The ANOVA the rule read (an empty one when none could be fitted).
    rule
        ``"lenth"``, ``"pooled anova"`` or ``"anova"``.
    active
        Terms the verdict calls active.
    lenth_active, anova_significant
        Terms beyond Lenth's ME; terms with ANOVA p < α.
    anova_labels
        Each term's ANOVA label (significant, not significant, pooled into error, —).
    flagged
        Pooled terms that failed the pooling check (rows of :func:`pooling_check`).
    has_own_error, pooled_anova, sparsity_fails
        The ANOVA's error has df of its own; it pooled by order; Lenth's ME exceeds the
        largest |effect|.
    alpha
        Level of the verdict.
    """

    terms: pd.DataFrame
    anova: AnovaResult
    rule: str
    active: list[str]
    lenth_active: list[str]
    anova_significant: list[str]
    anova_labels: dict[str, str]
    flagged: list[dict[str, float | str]]
    has_own_error: bool
    pooled_anova: bool
    sparsity_fails: bool
    alpha: float


def decide_verdicts(
    effects: EffectsResult, lenth: LenthResult, anova: AnovaResult | None, alpha: float = 0.05
) -> VerdictDecision:
    """The decision rule (see the module docstring): which test gives the verdict, and the
    terms it calls active; ``anova`` None when no ANOVA could be fitted."""
    if anova is None:
        anova = _no_anova()
    table = effects.table.sort_values("abs_effect", ascending=False).reset_index(drop=True)
    anova_p = dict(zip(anova.table["term"], anova.table["p"], strict=True))
    pooled = set(anova.pooled_terms)

    def anova_label(term: str) -> str:
        if term in pooled:
            return "pooled into error"
        p = anova_p.get(term, math.nan)
        if not np.isfinite(p):
            return "—"
        return "significant" if p < alpha else "not significant"

    labels = {t: anova_label(t) for t in table["term"]}
    flagged = [c for c in pooling_check(effects, anova, alpha) if c["flagged"]]
    has_own_error = anova.pooling_rule.startswith("none") and anova.df_resid >= 1
    pooled_anova = bool(pooled) and anova.pooling_rule.startswith("order")
    lenth_active = table.loc[table["abs_effect"] > lenth.me, "term"].tolist()
    anova_significant = [t for t in table["term"] if labels[t] == "significant"]
    if has_own_error:
        rule, active = "anova", anova_significant
    elif pooled_anova and not flagged:
        rule, active = "pooled anova", anova_significant
    else:
        rule, active = "lenth", lenth_active
    return VerdictDecision(
        terms=table,
        anova=anova,
        rule=rule,
        active=active,
        lenth_active=lenth_active,
        anova_significant=anova_significant,
        anova_labels=labels,
        flagged=flagged,
        has_own_error=has_own_error,
        pooled_anova=pooled_anova,
        sparsity_fails=lenth.me > float(table["abs_effect"].max()),
        alpha=alpha,
    )


def verdict_table(
    decision: VerdictDecision,
    effects: EffectsResult,
    lenth: LenthResult,
    max_alias_order: int | None = 2,
) -> pd.DataFrame:
    """One row per term (columns :data:`VERDICT_COLUMNS`), largest |effect| first: its
    contrast's share of the sum of squares, Lenth's t and p, both tests' labels, the
    verdict."""
    from scipy import stats  # deferred: scipy.stats is slow to import

    table, anova = decision.terms, decision.anova
    data = effects.data
    y = data[effects.response].to_numpy(dtype=float)
    yc = y - y.mean()
    coded = data[list(effects.factors)].astype(float)
    columns = model_matrix(coded, table["term"].tolist(), intercept=False)
    contrast_ss = [
        float((columns[t].to_numpy() @ yc) ** 2 / (columns[t].to_numpy() @ columns[t].to_numpy()))
        for t in table["term"]
    ]
    total_ss = float(yc @ yc)
    lenth_t = table["abs_effect"].to_numpy() / lenth.pse
    anova_p = dict(zip(anova.table["term"], anova.table["p"], strict=True))
    lenth_labels = [_lenth_label(a, lenth) for a in table["abs_effect"]]
    if decision.rule == "lenth":
        labels = lenth_labels
    else:
        labels = ["active" if t in decision.active else "not active" for t in table["term"]]
    return pd.DataFrame(
        {
            "term": table["term"],
            "aliases": [
                short_aliases(a, max_alias_order)
                for a in table.get("aliases", pd.Series([""] * len(table))).fillna("")
            ],
            "effect": table["effect"],
            "abs_effect": table["abs_effect"],
            "contrast_ss": contrast_ss,
            "ss_share": [ss / total_ss if total_ss > 0 else math.nan for ss in contrast_ss],
            "lenth_t": lenth_t,
            "lenth_p": 2.0 * stats.t.sf(lenth_t, lenth.df),
            "lenth": lenth_labels,
            "anova": [decision.anova_labels[t] for t in table["term"]],
            "anova_p": [anova_p.get(t, math.nan) for t in table["term"]],
            "verdict": labels,
        },
        columns=VERDICT_COLUMNS,
    )


def _rule_text(decision: VerdictDecision, lenth: LenthResult, unit: str | None) -> str:
    anova, alpha = decision.anova, decision.alpha
    if decision.rule == "anova":
        lof = anova.table.loc[anova.table["term"] == "Lack of fit", "p"]
        text = (
            f"ANOVA against an error with its own {anova.df_resid:g} df (replicates or centre "
            f"points): a term is active when p < {alpha:g}"
        )
        if not lof.empty:
            text += f"; lack of fit against pure error p = {float(lof.iloc[0]):.3g}"
        return text
    if decision.rule == "pooled anova":
        return (
            f"pooled ANOVA ({anova.pooling_rule}; {anova.df_resid:g} df), used because every "
            f"pooled term passed the check against the others: a term is active when "
            f"p < {alpha:g}"
        )
    return (
        f"Lenth (1989) for an unreplicated design: a term is active when |effect| > ME = "
        f"{_fmt(lenth.me, unit)} (α = {alpha:g}, {lenth.m} contrasts, d = {lenth.df:.3g}); "
        f"beyond SME = {_fmt(lenth.sme, unit)} it is active simultaneously for all "
        f"{lenth.m}"
    )


def _sparsity_sentence(decision: VerdictDecision, lenth: LenthResult, unit: str | None) -> str:
    top, u = decision.terms.iloc[0], f" {unit}" if unit else ""
    return (
        f"Effect sparsity fails: Lenth's ME ({_fmt(lenth.me, unit)}) is larger than the "
        f"largest effect ({top['term']}, {top['effect']:+.3g}{u}), so Lenth can call no "
        "term active. Lenth's PSE assumes that most effects are noise; with many "
        "mid-sized effects the median is inflated. This is not evidence that no factor "
        "matters: replicate runs, or fewer terms (a smaller model), are needed to judge "
        "them."
    )


def _flagged_sentence(decision: VerdictDecision, item: dict, unit: str | None) -> str:
    table, u = decision.terms, f" {unit}" if unit else ""
    term = str(item["term"])
    effect = float(table.loc[table["term"] == term, "effect"].iloc[0])
    return (
        f"{term} (effect {effect:+.3g}{u}) was pooled into the ANOVA's error but is not "
        f"noise: it carries {100 * float(item['share']):.0f} % of the error sum of squares "
        f"(F = {float(item['F']):.3g} against the other pooled terms, p = "
        f"{float(item['p']):.2g}). The residuals split by the sign of its column into two "
        f"groups near ±{abs(effect) / 2:.3g}{u} (bimodal), and the ANOVA's p-values rest "
        "on an error made mostly of this one term."
    )


def _reconciliation_sentence(
    decision: VerdictDecision, lenth: LenthResult, n_runs: int, unit: str | None
) -> str:
    anova, alpha = decision.anova, decision.alpha
    ms = anova.table.loc[anova.table["term"] == "Residual", "mean_sq"]
    sigma = math.sqrt(float(ms.iloc[0])) if not ms.empty else math.nan
    se = 2.0 * sigma / math.sqrt(n_runs)
    agree = set(decision.lenth_active) == set(decision.anova_significant)
    return (
        f"Lenth's ME calls {_names(decision.lenth_active)} active; the ANOVA with "
        f"{_names(sorted(set(anova.pooled_terms), key=str))} pooled into error "
        f"({anova.df_resid:g} df, σ̂ = {_fmt(sigma, unit)}, standard error of an effect "
        f"{_fmt(se, unit)}) gives p < {alpha:g} for {_names(decision.anova_significant)}. "
        + (
            "The two agree."
            if agree
            else "They differ because the ANOVA's error comes from the pooled terms "
            f"alone, while Lenth's PSE ({_fmt(lenth.pse, unit)}) is a robust scale of "
            f"all {lenth.m} effects."
        )
    )


def verdict_sentences(
    decision: VerdictDecision, lenth: LenthResult, n_runs: int, unit: str | None = None
) -> tuple[str, list[str]]:
    """The rule in one sentence, and the reasons in words: the sparsity and pooling checks,
    the reconciliation of Lenth and the ANOVA, a fold-over suggestion, the rule."""
    rule_text = _rule_text(decision, lenth, unit)
    anova, rule = decision.anova, decision.rule
    sentences = [_sparsity_sentence(decision, lenth, unit)] if decision.sparsity_fails else []
    sentences += [_flagged_sentence(decision, item, unit) for item in decision.flagged]
    if anova.pooled_terms and not decision.has_own_error:
        sentences.append(_reconciliation_sentence(decision, lenth, n_runs, unit))
    if rule == "lenth" and decision.pooled_anova and decision.flagged:
        sentences.append(
            "The verdict is Lenth's: the pooled ANOVA is shown but not used, because a pooled "
            "term failed the check."
        )
    elif rule == "lenth" and anova.pooled_terms:
        sentences.append(
            "The verdict is Lenth's: the ANOVA pooled what Lenth calls inactive, so it adds "
            "no independent test."
        )
    suggestion = fold_over_suggestion(decision.terms, decision.active)
    if suggestion:
        sentences.append(suggestion)
    sentences.append(f"Verdict rule: {rule_text}.")
    return rule_text, sentences


def term_verdicts(
    effects: EffectsResult,
    lenth: LenthResult,
    anova: AnovaResult | None,
    *,
    alpha: float = 0.05,
    unit: str | None = None,
    max_alias_order: int | None = 2,
) -> Verdicts:
    """Verdict per term, the rule that produced it, and the reasons in words: the decision
    (:func:`decide_verdicts`), its table (:func:`verdict_table`) and its prose
    (:func:`verdict_sentences`).

    Parameters
    ----------
    effects, lenth, anova
        The analysis of one response; ``anova`` None when no ANOVA could be fitted (Lenth
        alone gives the verdict).
    alpha
        Level of the verdict (Lenth's ME and the ANOVA's p-values).
    unit
        Unit of the response, used in the sentences.
    max_alias_order
        Longest alias word shown in the table (default 2: the aliases a screening verdict
        must name; the chains to 3-factor words are in ``alias_structure.csv``; None: all).
    """
    decision = decide_verdicts(effects, lenth, anova, alpha)
    table = verdict_table(decision, effects, lenth, max_alias_order)
    rule_text, sentences = verdict_sentences(decision, lenth, len(effects.data), unit)
    flagged_out = [
        {
            "term": str(c["term"]),
            "share_of_error_ss": float(c["share"]),
            "F": float(c["F"]),
            "p": float(c["p"]),
        }
        for c in decision.flagged
    ]
    return Verdicts(
        table,
        decision.rule,
        rule_text,
        sentences,
        decision.sparsity_fails,
        flagged_out,
        decision.active,
    )


def _no_anova() -> AnovaResult:
    """A stand-in with no terms, no pooling and no residual: Lenth alone decides."""
    empty = pd.DataFrame(columns=["term", "df", "sum_sq", "mean_sq", "F", "p"])
    return AnovaResult(
        table=empty,
        model_terms=[],
        pooled_terms=[],
        pooling_rule="no ANOVA",
        typ=2,
        r2=math.nan,
        adj_r2=math.nan,
        pred_r2=math.nan,
        press=math.nan,
        df_resid=0.0,
        fitted=np.array([]),
        residuals=np.array([]),
        coefficients=pd.DataFrame(),
    )


def _factors_of(word: str) -> frozenset[str]:
    return frozenset(word.lstrip("+-").split(":"))


def fold_over_suggestion(table: pd.DataFrame, active: list[str]) -> str | None:
    """The fold-over that separates active contrasts from their low-order aliases, in words.

    Two effects are aliased through the defining word that is their product (the symmetric
    difference of their factors). Reversing the signs of a factor in a second fraction
    removes every defining word that contains it, so:

    * an active main effect aliased with a two-factor interaction (resolution III): the full
      fold-over (all signs reversed) removes every odd-length word and frees all main
      effects from two-factor interactions (Montgomery 2013, Section 8.6);
    * only two-factor interactions aliased with each other (resolution IV, where a full
      fold-over changes nothing for them): fold on the one factor whose words separate the
      most (active contrast, alias) pairs (Montgomery 2013, Section 8.7).

    Parameters
    ----------
    table
        Effects with ``term`` and ``aliases`` columns (``"+K:S; -C:F:P"`` lists).
    active
        Terms the verdict calls active.

    Returns
    -------
    The suggestion, or None when no active contrast has an alias of at most two factors.
    """
    if "aliases" not in table:
        return None
    aliases = dict(zip(table["term"], table["aliases"].fillna(""), strict=True))
    pairs = [
        (term, word.lstrip("+-"))
        for term in active
        for word in _alias_list(str(aliases.get(term, "")))
        if len(_factors_of(word)) <= 2
    ]
    if not pairs:
        return None
    named = _names(sorted({t for t, _ in pairs}, key=lambda t: (t.count(":"), t)))
    if any(":" not in term for term, _ in pairs):
        how = (
            "a full fold-over (a second fraction with all signs reversed) separates every "
            "main effect from the two-factor interactions"
        )
    else:
        words = [_factors_of(t) ^ _factors_of(a) for t, a in pairs]
        factors = sorted(set().union(*words))
        best = max(factors, key=lambda f: (sum(f in w for w in words), -factors.index(f)))
        freed = [f"{t} from {a}" for (t, a), w in zip(pairs, words, strict=True) if best in w]
        how = (
            f"folding on {best} (a second fraction with only {best}'s signs reversed) "
            f"separates {', '.join(freed)}; a full fold-over would not separate "
            "two-factor interactions from each other"
        )
    return (
        f"Active contrasts {named} are aliased with other main effects or two-factor "
        f"interactions, so the cause cannot be named from these runs: {how}."
    )


def _alias_list(aliases: str) -> list[str]:
    return [a.strip() for a in aliases.split(";") if a.strip()]


def short_aliases(aliases: str, max_order: int | None = 3) -> str:
    """Alias list ``"+K:F:m_c; +C:K:F:S:C_F"`` cut to words of at most ``max_order``
    factors, as Minitab prints it; the number of longer words left out is appended."""
    words = _alias_list(aliases)
    if max_order is None:
        return "; ".join(words)
    kept = [w for w in words if len(w.lstrip("+-").split(":")) <= max_order]
    left = len(words) - len(kept)
    text = "; ".join(kept)
    if left:
        text += ("; " if text else "") + f"(+{left} longer)"
    return text
