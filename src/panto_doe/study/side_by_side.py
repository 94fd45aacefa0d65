"""``panto-doe compare A B``: two study results folders side by side.

For each response both studies analysed: the effects with each study's verdict, the ANOVA
rows, the key numbers, and where the two differ (effect signs, verdicts, the largest effects,
the mean level; per run when both ran the same design points). Reads only what the results
folders hold (``study.lock.yaml``, ``runs.csv``, ``verdicts.csv``/``effects.csv``,
``verdict.json``, ``lenth.json``, ``anova.csv``) and writes into the output folder
``side_by_side_effects.csv``, ``side_by_side_anova.csv``, ``side_by_side_runs.csv`` (same
design points only) and ``side_by_side.json``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from panto_doe.errors import InputError
from panto_doe.io import atomic_write_text, write_json
from panto_doe.results_folder import LOCK_FILE, RUNS_FILE, analysis_dir, read_lock

EFFECT_COLUMNS = ("effect", "verdict", "active")
ANOVA_COLUMNS = ("F", "p")


@dataclass(frozen=True)
class StudyResults:
    """What one results folder holds, as the comparison needs it."""

    label: str
    folder: Path
    lock: dict[str, Any]
    runs: pd.DataFrame

    @property
    def responses(self) -> list[str]:
        """Responses of the study, in its order."""
        return list(self.lock["study"]["responses"])

    def table(self, response: str, name: str) -> pd.DataFrame | None:
        """A CSV of the analysis of ``response`` (None when absent)."""
        path = analysis_dir(self.folder, response, self.responses) / name
        return pd.read_csv(path) if path.is_file() else None

    def json(self, response: str, name: str) -> dict[str, Any]:
        """A JSON file of the analysis of ``response`` ({} when absent)."""
        path = analysis_dir(self.folder, response, self.responses) / name
        return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else {}


def read_results(label: str, folder: Path) -> StudyResults:
    """The results folder ``folder`` under ``label``; InputError when it is not one."""
    for path in (folder / LOCK_FILE, folder / RUNS_FILE):
        if not path.is_file():
            raise InputError(
                "not a finished results folder",
                file=str(path),
                allowed="a folder written by 'panto-doe run'",
            )
    return StudyResults(label, folder, read_lock(folder), pd.read_csv(folder / RUNS_FILE))


def _effects(a: StudyResults, b: StudyResults, response: str) -> pd.DataFrame | None:
    """Effects and verdicts of both studies on the terms of either (outer join)."""
    tables = []
    for s in (a, b):
        t = s.table(response, "verdicts.csv")
        t = s.table(response, "effects.csv") if t is None else t
        if t is None:
            return None
        active = set(s.json(response, "verdict.json").get("active") or [])
        t = t.assign(
            verdict=t.get("verdict", pd.Series("—", index=t.index)), active=t["term"].isin(active)
        )
        tables.append(t[["term", *EFFECT_COLUMNS]].set_index("term").add_prefix(f"{s.label}_"))
    merged = tables[0].join(tables[1], how="outer").reset_index()
    ea, eb = merged[f"{a.label}_effect"], merged[f"{b.label}_effect"]
    merged["difference"] = eb - ea
    merged["same_sign"] = np.sign(ea) == np.sign(eb)
    # active or not by each study's own rule ("not shown active" by Lenth and "not active" by
    # a pooled ANOVA are the same verdict in different words)
    merged["same_verdict"] = merged[f"{a.label}_active"] == merged[f"{b.label}_active"]
    return merged.reindex(ea.abs().fillna(0).sort_values(ascending=False).index)


def _anova(a: StudyResults, b: StudyResults, response: str) -> pd.DataFrame | None:
    tables = [s.table(response, "anova.csv") for s in (a, b)]
    if any(t is None for t in tables):
        return None
    parts = [
        t[["term", "df", *ANOVA_COLUMNS]].set_index("term").add_prefix(f"{s.label}_")
        for s, t in zip((a, b), tables, strict=True)
    ]
    order = [*parts[0].index, *(t for t in parts[1].index if t not in parts[0].index)]
    order = [t for t in order if t != "Residual"] + ["Residual"] * ("Residual" in order)
    return parts[0].join(parts[1], how="outer").reindex(order).reset_index(names="term")


def _same_points(a: StudyResults, b: StudyResults) -> list[str] | None:
    """Factor names when both studies ran the same design points (same factors, levels and
    standard order), else None."""
    names = [f["name"] for f in a.lock["study"]["factors"]]
    if names != [f["name"] for f in b.lock["study"]["factors"]] or len(a.runs) != len(b.runs):
        return None
    key = ["std_order", *names]
    if any(k not in s.runs for s in (a, b) for k in key):
        return None
    left, right = (s.runs.sort_values("std_order")[key].to_numpy(float) for s in (a, b))
    return names if np.allclose(left, right) else None


def _runs(a: StudyResults, b: StudyResults, response: str, names: list[str]) -> pd.DataFrame:
    left = a.runs.sort_values("std_order")
    right = b.runs.sort_values("std_order")
    frame = left[["std_order", *names]].reset_index(drop=True)
    frame[f"{a.label}_{response}"] = left[response].to_numpy(float)
    frame[f"{b.label}_{response}"] = right[response].to_numpy(float)
    return frame


def _differences(
    a: StudyResults, b: StudyResults, response: str, effects: pd.DataFrame | None
) -> dict[str, Any]:
    """Numbers of where the two differ on ``response``."""
    out: dict[str, Any] = {
        "mean": {s.label: float(pd.to_numeric(s.runs[response]).mean()) for s in (a, b)},
        "rule": {s.label: s.json(response, "verdict.json").get("rule") for s in (a, b)},
        "lenth_me": {s.label: s.json(response, "lenth.json").get("me") for s in (a, b)},
        "unit": a.json(response, "summary.json").get("response_unit"),
    }
    surfaces = {s.label: s.json(response, "response_surface.json").get("canonical") for s in (a, b)}
    if any(surfaces.values()):
        out["surface"] = {k: v for k, v in surfaces.items() if v}
    if effects is not None:
        both = effects.dropna(subset=[f"{a.label}_effect", f"{b.label}_effect"])
        out["sign_flips"] = both.loc[~both["same_sign"], "term"].tolist()
        out["verdict_changes"] = both.loc[~both["same_verdict"], "term"].tolist()
        out["largest"] = {
            s.label: both.reindex(both[f"{s.label}_effect"].abs().sort_values().index[::-1])[
                "term"
            ].tolist()[:3]
            for s in (a, b)
        }
        out["active"] = {s.label: s.json(response, "verdict.json").get("active") for s in (a, b)}
    return out


def _agreement(runs: pd.DataFrame, a: str, b: str) -> dict[str, float]:
    from scipy import stats

    x, y = runs[a].to_numpy(float), runs[b].to_numpy(float)
    ok = np.isfinite(x) & np.isfinite(y)
    return {
        "pearson_r": float(np.corrcoef(x[ok], y[ok])[0, 1]),
        "spearman_rho": float(stats.spearmanr(x[ok], y[ok]).statistic),
        "rmse": float(np.sqrt(np.mean((y[ok] - x[ok]) ** 2))),
        "n_runs": int(ok.sum()),
    }


def compare_two(a: StudyResults, b: StudyResults, out: Path) -> dict[str, Any]:
    """Write the side-by-side tables and ``side_by_side.json`` of ``a`` and ``b`` into
    ``out``; return the summary (per common response: its differences)."""
    common = [r for r in a.responses if r in b.responses]
    if not common:
        raise InputError(
            "the two studies share no response",
            field="responses",
            value=f"{a.label}: {a.responses}; {b.label}: {b.responses}",
            allowed="two results folders with a response in common",
        )
    names = _same_points(a, b)
    summary: dict[str, Any] = {
        "labels": [a.label, b.label],
        "same_design_points": names is not None,
    }
    tables: dict[str, list[pd.DataFrame]] = {"effects": [], "anova": [], "runs": []}
    for response in common:
        effects, anova = _effects(a, b, response), _anova(a, b, response)
        item = _differences(a, b, response, effects)
        if names is not None:
            runs = _runs(a, b, response, names)
            item["per_run"] = _agreement(runs, f"{a.label}_{response}", f"{b.label}_{response}")
            tables["runs"].append(runs.assign(response=response))
        for kind, frame in (("effects", effects), ("anova", anova)):
            if frame is not None:
                tables[kind].append(frame.assign(response=response))
        summary[response] = item
    out.mkdir(parents=True, exist_ok=True)
    for kind, frames in tables.items():
        if frames:
            atomic_write_text(
                out / f"side_by_side_{kind}.csv", pd.concat(frames).to_csv(index=False)
            )
    write_json(out / "side_by_side.json", summary)
    return summary


def about(s: StudyResults) -> dict[str, Any]:
    """The key facts of one study for the comparison's first table and key numbers."""
    # deferred: the report modules load matplotlib
    from panto_doe.report import key_results

    study = s.lock["study"]
    ok = int((s.runs["status"] == "ok").sum()) if "status" in s.runs else len(s.runs)
    return {
        "label": s.label,
        "folder": str(s.folder),
        "study": study["name"],
        "design": study["design"]["type"],
        "factors": ", ".join(f["name"] for f in study["factors"]),
        "parameter set": s.lock["parameter_set"]["name"],
        "runs": f"{ok} of {len(s.runs)} ok",
        "responses": ", ".join(s.responses),
        "key_results": key_results(s.folder),
    }


def compare(folders: dict[str, Path], out: Path) -> dict[str, Any]:
    """``panto-doe compare``: two folders side by side (with the paper's Table 3 beside them
    when both are Table 3 studies); one or more than two: the paper's Table 3 beside each.

    Returns
    -------
    ``{"side_by_side": ..., "table3": ...}`` with the summary of what was compared.
    """
    # deferred: the report modules load matplotlib
    from panto_doe.report.comparison import comparison_sections
    from panto_doe.report.page import write_page
    from panto_doe.report.reference import REFERENCE_NAME
    from panto_doe.report.side_by_side_page import side_by_side_sections
    from panto_doe.study.compare import table3_tables

    result: dict[str, Any] = {}
    if len(folders) != 2:
        summary, runs, effects = table3_tables(folders, out)
        write_page(
            out, "Table 3 comparison — panto_doe", comparison_sections(out, runs, effects, summary)
        )
        return {"table3": summary}
    a, b = (read_results(label, Path(folder)) for label, folder in folders.items())
    result["side_by_side"] = compare_two(a, b, out)
    sections = side_by_side_sections(out, result["side_by_side"], [about(a), about(b)])
    if all(s.lock["study"].get("reference") == REFERENCE_NAME for s in (a, b)):
        summary, runs, effects = table3_tables(folders, out)
        result["table3"] = summary
        sections += comparison_sections(out, runs, effects, summary)
    write_page(out, f"{a.label} beside {b.label} — panto_doe", sections)
    return result
