"""The paper's Table 3, transcribed, and the comparison of a study's effects with it.

Transcribed from Larsson, T. & Drugge, L., "Dynamic behaviour of pantographs due to
different wear situations" (Luleå University of Technology),
Table 3 "Factorial design result": 2^4 in C, K, F, S at 220 km/h, response = sum of the
standard deviations of the contact forces of the two collector strips [N], 16 runs in
standard (Yates) order, and the printed effects row "Values".

The printed C×S effect (+4) disagrees with the 16 printed values (which give −3.75); both are
shown, and the comparison uses the printed row as the paper states it.
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd

REFERENCE_NAME = "larsson_drugge_table3"
#: The response of Table 3: σ_front + σ_rear.
TABLE3_RESPONSE = "sum_std_N"
FACTORS = ("C", "K", "F", "S")
#: Table 3, right column, runs 1–16 (standard order: C fastest, then K, F, S) [N].
TABLE3_VALUES_N = (28, 17, 28, 16, 16, 14, 14, 13, 33, 17, 55, 22, 17, 15, 22, 17)
#: Table 3, last row "Values": the printed effects [N], terms as in the paper's columns.
TABLE3_PRINTED_EFFECTS_N = {
    "C": -10,
    "K": 4,
    "F": -11,
    "S": 6,
    "C:K": -3,
    "C:F": 8,
    "C:S": 4,
    "K:F": -3,
    "K:S": 5,
    "F:S": -3,
    "C:K:F": 2,
    "C:K:S": -2,
    "C:F:S": 3,
    "K:F:S": -2,
    "C:K:F:S": 2,
}


def _terms() -> list[tuple[str, ...]]:
    """All interaction terms of C, K, F, S in the paper's column order."""
    return [combo for order in range(1, 5) for combo in itertools.combinations(FACTORS, order)]


def effects_from_values() -> dict[str, float]:
    """Effects recomputed from the 16 printed values (contrast / 8)."""
    signs = np.array(
        [[1 if (run >> bit) & 1 else -1 for bit in range(4)] for run in range(16)], dtype=float
    )
    values = np.asarray(TABLE3_VALUES_N, dtype=float)
    effects = {}
    for term in _terms():
        column = np.prod([signs[:, FACTORS.index(name)] for name in term], axis=0)
        effects[":".join(term)] = float(column @ values / 8.0)
    return effects


def normalise_term(term: str) -> str:
    """``C:K``, ``C*K``, ``CxK`` and ``K:C`` all become ``C:K`` (paper order)."""
    parts = [p for p in term.replace("*", ":").replace("x", ":").split(":") if p]
    if not set(parts) <= set(FACTORS):
        return term
    return ":".join(sorted(parts, key=FACTORS.index))


def compare_effects(effects: pd.DataFrame) -> pd.DataFrame:
    """A study's effects beside Table 3.

    Parameters
    ----------
    effects : DataFrame
        ``effects.csv`` of the study (columns ``term``, ``effect``).

    Returns
    -------
    DataFrame
        ``term``, ``effect_N`` (study), ``seed_printed_N``, ``seed_from_values_N``,
        ``same_sign`` (study vs printed), in the paper's column order.
    """
    study = {
        normalise_term(str(t)): float(e)
        for t, e in zip(effects["term"], effects["effect"], strict=True)
    }
    recomputed = effects_from_values()
    rows = []
    for term in (":".join(t) for t in _terms()):
        ours = study.get(term, np.nan)
        printed = TABLE3_PRINTED_EFFECTS_N[term]
        rows.append(
            {
                "term": term,
                "effect_N": ours,
                "seed_printed_N": printed,
                "seed_from_values_N": recomputed[term],
                "same_sign": bool(np.sign(ours) == np.sign(printed)) if np.isfinite(ours) else None,
            }
        )
    return pd.DataFrame(rows)


def printed_differs(comparison: pd.DataFrame, tolerance_N: float = 1.0) -> pd.Series:
    """Terms whose printed effect disagrees with the paper's own 16 values: a sign change, or
    more than ``tolerance_N`` apart (the printed row is rounded to whole newtons)."""
    printed, recomputed = comparison["seed_printed_N"], comparison["seed_from_values_N"]
    return (np.sign(printed) != np.sign(recomputed)) | ((printed - recomputed).abs() > tolerance_N)


def typo_note(comparison: pd.DataFrame) -> str:
    """A sentence naming the printed effects that the paper's own values contradict."""
    bad = comparison[printed_differs(comparison)]
    if bad.empty:
        return "Every printed effect agrees with the paper's own 16 values (to rounding)."
    listed = "; ".join(
        f"{t}: printed {p:+g} N, from its values {v:+.3g} N"
        for t, p, v in zip(
            bad["term"], bad["seed_printed_N"], bad["seed_from_values_N"], strict=True
        )
    )
    return (
        f"The paper's printed effects row disagrees with its own 16 values for {listed} "
        "(a typo in the paper); sign comparisons below use the printed row, as the paper states "
        "it, and the effects recomputed from the values are shown beside it."
    )


def compare_runs(runs: pd.DataFrame, response: str = TABLE3_RESPONSE) -> pd.DataFrame:
    """The study's 16 runs beside the paper's Table 3 values, matched by standard order.

    Parameters
    ----------
    runs : DataFrame
        ``runs.csv`` (columns ``run_id``, ``std_order``, ``status``, the response).

    Returns
    -------
    DataFrame
        ``std_order``, ``run_id``, ``seed_N``, ``model_N`` (NaN for a failed run),
        ``difference_N`` (model − seed).
    """
    ok = runs if "status" not in runs else runs[runs["status"] == "ok"]
    model = dict(zip(ok["std_order"].astype(int), ok[response].astype(float), strict=True))
    ids = dict(zip(runs["std_order"].astype(int), runs["run_id"], strict=True))
    rows = [
        {
            "std_order": order,
            "run_id": ids.get(order),
            "seed_N": float(seed),
            "model_N": model.get(order, np.nan),
        }
        for order, seed in enumerate(TABLE3_VALUES_N, start=1)
    ]
    table = pd.DataFrame(rows)
    table["difference_N"] = table["model_N"] - table["seed_N"]
    return table


def run_agreement(table: pd.DataFrame) -> dict[str, float | int]:
    """Pearson r, Spearman ρ, RMSE and means of :func:`compare_runs`' finite pairs."""
    from scipy import stats

    pairs = table.dropna(subset=["model_N"])
    seed, model = pairs["seed_N"].to_numpy(), pairs["model_N"].to_numpy()
    enough = len(pairs) >= 3
    return {
        "n_runs": len(pairs),
        "pearson_r": float(stats.pearsonr(seed, model)[0]) if enough else float("nan"),
        "spearman_rho": float(stats.spearmanr(seed, model)[0]) if enough else float("nan"),
        "rmse_N": float(np.sqrt(np.mean((model - seed) ** 2))) if len(pairs) else float("nan"),
        "mean_seed_N": float(seed.mean()) if len(pairs) else float("nan"),
        "mean_model_N": float(model.mean()) if len(pairs) else float("nan"),
    }
