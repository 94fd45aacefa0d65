"""The self-contained ``report.html`` of a results folder, rebuilt from the folder alone.

Inputs (all in the results folder): ``study.lock.yaml``, ``design.csv``, ``runs.csv``, the
analysis files of each response (``effects.csv``, ``lenth.json``, ``anova.csv``, any other
CSV such as response-surface coefficients, and PNG figures) in the folder itself for the
first response and in ``analysis/<response>/`` for the others. The report's own figures
(speed sweeps, criteria, Table 3 comparison) are regenerated into ``figures/``. Images are
embedded as base64 data URIs, so the file can be mailed on its own.
"""

from __future__ import annotations

import html
import json
import math
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pandas as pd

from panto_doe.errors import InputError
from panto_doe.figure_files import write_figure
from panto_doe.report import figures
from panto_doe.report.optimization import desirability_key, desirability_section, ridge_section
from panto_doe.report.page import ANOVA_TITLES, write_page
from panto_doe.report.page import image as _image
from panto_doe.report.page import table as _table
from panto_doe.report.reference import (
    REFERENCE_NAME,
    TABLE3_RESPONSE,
    typo_note,
)
from panto_doe.results_folder import (
    ANALYSIS_ERRORS_FILE,
    CRITERIA_FILE,
    DESIGN_CODED_FILE,
    DESIGN_FILE,
    FIGURES_DIR,
    RUNS_FILE,
    TABLE3_AGREEMENT_FILE,
    TABLE3_COMPARISON_FILE,
    TABLE3_RUNS_FILE,
    analysis_dir,
    read_lock,
)

#: Files of an analysis folder shown in their own sections (not as generic tables).
NAMED_ANALYSIS_FILES = (
    "effects.csv",
    "anova.csv",
    "coefficients.csv",
    "lenth.json",
    "verdicts.csv",
    "alias_structure.csv",
    "response_surface_coefficients.csv",
    "response_surface_anova.csv",
    "ridge.csv",
)
#: Tables of the results folder itself, shown in their own sections.
_FOLDER_TABLES = (
    DESIGN_FILE,
    DESIGN_CODED_FILE,
    RUNS_FILE,
    CRITERIA_FILE,
    TABLE3_COMPARISON_FILE,
    TABLE3_RUNS_FILE,
)


def _read_csv(path: Path) -> pd.DataFrame | None:
    if not path.is_file():
        return None
    try:
        return pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as error:
        raise InputError(f"unreadable table: {error}", file=str(path)) from None


def _command_line_rows(command_line: dict[str, Any] | None) -> list[tuple[str, str]]:
    """The summary row of what ``--param-set`` / ``--set`` changed (none: no row)."""
    if not command_line:
        return []
    parts = []
    if command_line.get("param_set"):
        parts.append(f"--param-set {command_line['param_set']}")
    parts.extend(f"--set {k}={v:g}" for k, v in (command_line.get("set") or {}).items())
    return [("command line (not in the study file)", " ".join(parts))]


def _summary(lock: dict[str, Any], runs: pd.DataFrame | None) -> str:
    study = lock["study"]
    n_runs = lock["design"]["n_runs"]
    if runs is not None and "status" in runs:
        done = f"{int((runs['status'] == 'ok').sum())} of {len(runs)} runs ok"
    else:
        done = "not run yet"
    speeds = lock.get("speeds_kmh") or []
    speed_text = ", ".join(f"{s:g}" for s in speeds) + " km/h" if speeds else "a factor"
    rows = [
        ("study", study["name"]),
        ("description", study.get("description") or ""),
        ("study file", f"{lock.get('study_file')} (sha256 {str(lock.get('study_sha256'))[:12]}…)"),
        ("parameter set", lock["parameter_set"]["reference"]),
        *_command_line_rows(lock.get("command_line")),
        ("design", f"{study['design']['type']}, seed {lock['seed']}, {n_runs} runs ({done})"),
        ("speeds", speed_text),
        (
            "spans",
            f"{study['run']['n_spans']} spans, evaluation window "
            f"{study['run']['eval_spans']} [first, last)",
        ),
        ("statistics", _band_text(lock.get("statistics"))),
        ("responses", ", ".join(study["responses"])),
        ("versions", ", ".join(f"{k} {v}" for k, v in lock["versions"].items())),
    ]
    body = "".join(
        f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in rows
    )
    factors = pd.DataFrame(study["factors"]) if study["factors"] else None
    factor_html = _table(factors, "factors") if factors is not None else "<p>No factors.</p>"
    return f'<table class="summary">{body}</table>{factor_html}'


def _band_text(band: dict[str, Any] | None) -> str:
    """What the responses read, in words, from the lock's ``statistics`` entry."""
    if not band:
        return "not recorded (a results folder written before the band was recorded)"
    step = f"solver step {band['time_step_s']:g} s"
    if band["time_step_s"] > band["verified_time_step_s"]:
        step += f", coarser than the {band['verified_time_step_s']:g} s verified"
    return f"{band['band']}; {step}"


def _parameters(lock: dict[str, Any]) -> str:
    parameters = lock["parameter_set"]
    study = lock["study"]
    varied = {f["path"]: f["name"] for f in study["factors"]}
    overrides = study["model"]["overrides"]
    rows = []
    for path, value in parameters["values"].items():
        if path in varied:
            note = f"varied as factor {varied[path]}"
        elif path in overrides:
            note = f"override {overrides[path]:g}"
        else:
            note = ""
        rows.append(
            {
                "path": path,
                "value": value,
                "source": parameters["sources"][path],
                "in this study": note,
            }
        )
    return _table(pd.DataFrame(rows), f"parameter set {parameters['name']}")


def _failed(runs: pd.DataFrame, out_dir: Path) -> str:
    bad = runs[runs["status"] != "ok"]
    if bad.empty:
        return "<p>All runs finished.</p>"
    shown = bad[["run_id", "status", "error"]]
    text = (
        f'<p class="warn">{len(bad)} run(s) failed or timed out; the analysis used the '
        "runs that exist.</p>" + _table(shown)
    )
    errors = out_dir / ANALYSIS_ERRORS_FILE
    if errors.is_file():
        text += "<p>Analyses the lost runs made impossible:</p><pre>"
        text += html.escape(errors.read_text(encoding="utf-8")) + "</pre>"
    return text


def _read_criteria(out_dir: Path) -> pd.DataFrame | None:
    """The criteria table the study wrote (:mod:`panto_doe.study.criteria`), None without."""
    table = _read_csv(out_dir / CRITERIA_FILE)
    if table is not None:
        for column in ("no_contact_loss_risk", "std_within_0.3_mean"):
            table[column] = table[column].astype(bool)
    return table


def _criteria(out_dir: Path) -> str:
    table = _read_criteria(out_dir)
    if table is None:
        return f"<p>No {CRITERIA_FILE}: the runs give no total.mean_N / total.std_N.</p>"
    loss = int((~table["no_contact_loss_risk"]).sum())
    sigma = int((~table["std_within_0.3_mean"]).sum())
    return (
        f"<p>Both strips together. F_m − 3σ > 0 (Larsson & Drugge, Eq. 1) fails in {loss} of "
        f"{len(table)} runs; σ ≤ 0.3 F_m (TSI) fails in {sigma} of {len(table)} runs.</p>"
        + _table(table)
    )


def _sweeps(runs: pd.DataFrame, out_dir: Path) -> str:
    ok = runs[runs["status"] == "ok"]
    if "speed_kmh" not in ok or ok["speed_kmh"].nunique() < 2:
        return ""
    needed = ("total.mean_N", "total.stat_max_N", "total.stat_min_N", "total.std_N")
    if any(c not in ok for c in needed):
        return "<p>The run table lacks the total-force statistics for a sweep plot.</p>"
    group = "case" if "case" in ok and ok["case"].nunique() > 1 else None
    figure_dir = out_dir / FIGURES_DIR
    write_figure(figures.speed_sweep_figure(ok, group), figure_dir / "speed_sweep")
    write_figure(figures.sigma_ratio_figure(ok, group), figure_dir / "sigma_ratio")
    return (
        "<h2>Speed sweep</h2>"
        + _image(
            figure_dir / "speed_sweep.png",
            "Mean contact force F_m (solid) and F_m ± 3σ (dashed), both strips; "
            "EN 50367 target drawn for reference",
        )
        + _image(figure_dir / "sigma_ratio.png", "σ / F_m against speed with the limit 0.3")
    )


def _read_json(path: Path) -> dict[str, Any] | None:
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise InputError(f"unreadable JSON: {error}", file=str(path)) from None


def _num(value: object, unit: str | None = None, digits: int = 3) -> str:
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return "—"
    return f"{value:.{digits}g}" + (f" {unit}" if unit else "")


def _reference(out_dir: Path) -> str:
    """The paper's Table 3 beside the study, from the files the analysis wrote
    (:mod:`panto_doe.study.table3`)."""
    comparison = _read_csv(out_dir / TABLE3_COMPARISON_FILE)
    if comparison is None:
        return ""
    same = int(comparison["same_sign"].fillna(False).sum())
    figure_dir = out_dir / FIGURES_DIR
    write_figure(figures.reference_effects_figure(comparison), figure_dir / "table3")
    parts = [
        "<h3>Beside the paper's Table 3</h3>",
        f"<p>{html.escape(typo_note(comparison))}</p>",
        f"<p>{same} of {len(comparison)} effects have the sign printed in Table 3. With one "
        "unreplicated run per cell, Lenth's margin of error on the paper's own effects is about "
        "11.6 N, so even C and F sit near it.</p>",
    ]
    runs = _read_csv(out_dir / TABLE3_RUNS_FILE)
    agreement = _read_json(out_dir / TABLE3_AGREEMENT_FILE)
    if runs is not None and agreement is not None:
        write_figure(figures.reference_runs_figure(runs, agreement), figure_dir / "table3_runs")
        parts.append(
            f"<p>Per run ({agreement['n_runs']} of 16): Pearson r = "
            f"{_num(agreement['pearson_r'])}, Spearman ρ = {_num(agreement['spearman_rho'])}, "
            f"RMSE = {_num(agreement['rmse_N'], 'N')}; mean {_num(agreement['mean_model_N'], 'N')}"
            f" (seed {_num(agreement['mean_seed_N'], 'N')}). Written to {TABLE3_RUNS_FILE} and "
            f"{TABLE3_AGREEMENT_FILE}.</p>"
            + _image(figure_dir / "table3_runs.png", "Per run: the paper's Table 3 vs this study")
        )
    parts.append(_table(comparison))
    parts.append(
        _image(
            figure_dir / "table3.png",
            "Effects of this study beside Table 3 (printed, and recomputed from its values)",
        )
    )
    return "".join(parts)


def _lenth_text(values: dict[str, Any], unit: str | None) -> str:
    lost = values.get("lost_runs") or []
    return (
        f"<p>Lenth (1989), m = {values.get('m')} contrasts: PSE = {_num(values.get('pse'), unit)}; "
        f"ME = {_num(values.get('me'), unit)} (t(1 − α/2; d = {_num(values.get('df'))}) = "
        f"{_num(values.get('t_me'), None, 4)}, α = {values.get('alpha')}); SME = "
        f"{_num(values.get('sme'), unit)} (t = {_num(values.get('t_sme'), None, 4)}). "
        f"{values.get('n_runs_used')} runs used; "
        + (f"lost runs: {html.escape(', '.join(map(str, lost)))}." if lost else "no run lost.")
        + "</p>"
    )


def _verdict_section(folder: Path, summary: dict[str, Any] | None) -> str:
    verdict = _read_json(folder / "verdict.json")
    table = _read_csv(folder / "verdicts.csv")
    if verdict is None or table is None:
        return ""
    unit = (summary or {}).get("response_unit")
    u = f" [{unit}]" if unit else ""
    shown = table.rename(
        columns={"effect": f"effect{u}", "abs_effect": f"|effect|{u}", "ss_share": "share of SS"}
    )
    if shown["aliases"].isna().all():
        shown = shown.drop(columns=["aliases"])
    items = "".join(f"<li>{html.escape(t)}</li>" for t in verdict.get("sentences", []))
    return (
        "<h3>Verdict per term</h3>"
        f"<ul>{items}</ul>"
        + _table(shown, "one verdict per term (largest |effect| first)")
        + f'<p class="meta">{html.escape(str(verdict.get("software_note", "")))}</p>'
    )


def _with_total(anova: pd.DataFrame, summary: dict[str, Any] | None) -> pd.DataFrame:
    """The ANOVA table with its Total row (corrected total DF and SS, from the analysis)."""
    total = (summary or {}).get("ss_total")
    if total is None or not math.isfinite(total):
        return anova
    row = pd.DataFrame([{"term": "Total", "df": summary.get("df_total"), "sum_sq": total}])
    return pd.concat([anova, row], ignore_index=True)


def _coefficients_section(folder: Path, unit: str | None) -> str:
    coefficients = _read_csv(folder / "coefficients.csv")
    if coefficients is None or coefficients.empty:
        return ""
    u = f" [{unit}]" if unit else ""
    shown = coefficients.rename(
        columns={
            **ANOVA_TITLES,
            "effect": f"Effect{u}",
            "coefficient": f"Coef{u}",
            "std_err": f"SE Coef{u}",
        }
    )
    return (
        "<h3>Coded coefficients</h3>"
        "<p>The ANOVA model's terms in coded units (−1, +1): Effect = 2 × Coef; SE Coef from "
        "the model's error term (pooled terms included), T-value = Coef / SE Coef.</p>"
        + _table(shown)
    )


def _anova_section(anova: pd.DataFrame, summary: dict[str, Any] | None) -> str:
    anova = _with_total(anova, summary)
    text = "<h3>ANOVA</h3>"
    if summary:
        text += (
            f"<p>Error term: {html.escape(str(summary.get('pooling_rule')))}. "
            "Pooled into error: "
            + html.escape(", ".join(summary.get("pooled_terms") or []) or "none")
            + "."
            f" R² = {_num(summary.get('r2'))}, adjusted R² = {_num(summary.get('adj_r2'))}, "
            f"predicted R² = {_num(summary.get('pred_r2'))}.</p>"
        )
    return text + _table(anova.rename(columns=ANOVA_TITLES))


def _alias_section(folder: Path, summary: dict[str, Any] | None) -> str:
    aliases = _read_csv(folder / "alias_structure.csv")
    if aliases is None:
        return ""
    summary = summary or {}
    head = (
        f"<p>Resolution {html.escape(str(summary.get('resolution_roman', '?')))}. Defining "
        f"relation: {html.escape(str(summary.get('defining_relation', '')))}. Each contrast "
        "estimates the sum of its chain; chains shown to 3-factor words (as Minitab prints "
        "them), complete chains below.</p>"
    )
    short = aliases[["term", "chain", "longer_words_left_out"]]
    full = aliases[["term", "full_chain"]]
    return (
        "<h3>Alias structure</h3>"
        + head
        + _table(short)
        + "<details><summary>complete alias chains</summary>"
        + _table(full)
        + "</details>"
    )


def _canonical_section(folder: Path) -> str:
    surface = _read_json(folder / "response_surface.json")
    if surface is None or "canonical" not in surface:
        return ""
    c = surface["canonical"]
    units = surface.get("units") or {}
    unit = surface.get("response_unit")

    def point(values: dict[str, Any], natural: bool = True) -> str:
        return ", ".join(
            f"{k} = {_num(v, units.get(k) if natural else None, 4)}"
            for k, v in (values or {}).items()
        )

    lines = [
        f"The fitted surface has {html.escape(str(c.get('nature_text')))}.",
        (
            f"Stationary point: {point(c.get('stationary_natural'))} (coded "
            f"{point(c.get('stationary_coded'), natural=False)}), predicted "
            f"{_num(c.get('stationary_response'), unit, 4)}; "
            + ("inside" if c.get("stationary_inside_region") else "outside")
            + " the design region."
        )
        if c.get("stationary_response") is not None
        else "No stationary point (the quadratic part is singular).",
        "Eigenvalues (coded units): "
        + ", ".join(
            f"λ{i + 1} = {_num(v, None, 4)} along w{i + 1} "
            f"({point(c['eigenvectors'].get(f'w{i + 1}'), natural=False)})"
            for i, v in enumerate(c.get("eigenvalues") or [])
        )
        + ".",
        f"Within the design region ({html.escape(str(c.get('region')))}): lowest predicted "
        f"{_num(c['region_minimum']['response'], unit, 4)} at "
        f"{point(c['region_minimum']['natural'])}; "
        f"highest {_num(c['region_maximum']['response'], unit, 4)} at "
        f"{point(c['region_maximum']['natural'])}.",
        f"Fit: R² = {_num(surface.get('r2'))}, adjusted R² = {_num(surface.get('adj_r2'))}, "
        f"predicted R² = {_num(surface.get('pred_r2'))} (— when a run has leverage 1), "
        f"{_num(surface.get('df_resid'))} residual df.",
    ]
    text = "<h3>Canonical analysis</h3><ul>" + "".join(f"<li>{x}</li>" for x in lines) + "</ul>"
    for name, title in (
        ("response_surface_coefficients.csv", "coefficients (coded units)"),
        ("response_surface_anova.csv", "ANOVA of the quadratic model"),
    ):
        table = _read_csv(folder / name)
        if table is not None:
            text += f"<h3>{html.escape(title)}</h3>" + _table(table)
    return text


def _sensitivity_figure(indices: pd.DataFrame, response: str) -> tuple[figures.Figure, str]:
    """The figure of a ``sensitivity.csv`` (by its columns: a Sobol', a Morris or a Latin
    hypercube analysis) and its caption."""
    if "ST" in indices:
        return figures.sobol_figure(indices, response), "Sobol' indices S1 and ST"
    if "mu_star" in indices:
        caption = "Morris screening, μ* against σ of the elementary effects"
        return figures.morris_figure(indices, response), caption
    caption = "standardised regression and partial rank correlation coefficients (Latin hypercube)"
    return figures.sensitivity_figure(indices, response), caption


def _analysis(folder: Path, response: str, reference: bool, out_dir: Path) -> str:
    parts = [f"<h2>Analysis of {html.escape(response)}</h2>"]
    summary = _read_json(folder / "summary.json")
    unit = (summary or {}).get("response_unit")
    parts.append(_verdict_section(folder, summary))
    effects = _read_csv(folder / "effects.csv")
    if effects is not None:
        text = _table(effects)
        if len(parts[-1]):  # the verdict table shows the effects: the raw file folded
            text = f"<details><summary>effects.csv ({len(effects)} rows)</summary>{text}</details>"
        parts.append("<h3>Effects</h3>" + text)
        if reference:
            parts.append(_reference(out_dir))
    values = _read_json(folder / "lenth.json")
    if values is not None:
        parts.append(_lenth_text(values, unit))
    parts.append(_alias_section(folder, summary))
    anova = _read_csv(folder / "anova.csv")
    if anova is not None:
        parts.append(_anova_section(anova, summary))
        parts.append(_coefficients_section(folder, unit))
    parts.append(_canonical_section(folder))
    surface_unit = (_read_json(folder / "response_surface.json") or {}).get("response_unit")
    parts.append(ridge_section(folder, response, out_dir / FIGURES_DIR, surface_unit))
    for csv in sorted(folder.glob("*.csv")):
        if csv.name in NAMED_ANALYSIS_FILES or csv.name in _FOLDER_TABLES:
            continue
        if csv.name == "sensitivity.csv":
            continue
        table = _read_csv(csv)
        if table is not None:
            parts.append(f"<h3>{html.escape(csv.stem.replace('_', ' '))}</h3>" + _table(table))
    indices = _read_csv(folder / "sensitivity.csv")
    if indices is not None:
        parts.append("<h3>sensitivity</h3>" + _table(indices))
        stem = f"sensitivity_{response}".replace(".", "_")
        figure, caption = _sensitivity_figure(indices, response)
        write_figure(figure, out_dir / FIGURES_DIR / stem)
        parts.append(_image(out_dir / FIGURES_DIR / f"{stem}.png", f"{response}: {caption}"))
    for note in sorted(folder.glob("*.txt")):
        if note.name == ANALYSIS_ERRORS_FILE:
            continue  # shown with the failed runs
        parts.append(f"<pre>{html.escape(note.read_text(encoding='utf-8'))}</pre>")
    for png in sorted(folder.glob("*.png")):
        parts.append(_image(png, f"{response}: {png.stem.replace('_', ' ')}"))
    parts = [p for p in parts if p]
    return "".join(parts) if len(parts) > 1 else ""


def key_results(out_dir: Path) -> list[str]:
    """The numbers an engineer reads first, from the results folder: runs done, criteria,
    the largest effects with their verdict (or the stationary point of a response surface),
    the agreement with the paper's Table 3."""
    out_dir = Path(out_dir)
    lock = read_lock(out_dir)
    study = lock["study"]
    runs = _read_csv(out_dir / RUNS_FILE)
    if runs is None:
        return ["not run yet."]
    response = study["responses"][0]
    primary = analysis_dir(out_dir, response, list(study["responses"]))
    items = []
    ok = runs[runs["status"] == "ok"]
    items.append(f"{len(ok)} of {len(runs)} runs finished.")
    table = _read_criteria(out_dir)
    if table is not None and len(table):
        risky = table["run_id"][~table["no_contact_loss_risk"].to_numpy()].tolist()
        items.append(
            f"Contact-loss risk F_m − 3σ ≤ 0 in {len(risky)} run(s)"
            + (
                f" ({', '.join(map(str, risky[:6]))}{', …' if len(risky) > 6 else ''})"
                if risky
                else ""
            )
            + f"; σ > 0.3 F_m in {int((~table['std_within_0.3_mean']).sum())} run(s)."
        )
    effects = _read_csv(primary / "effects.csv")
    summary = _read_json(primary / "summary.json") or {}
    unit = summary.get("response_unit")
    u = f" {unit}" if unit else ""
    if effects is not None and len(effects):
        top = effects.reindex(effects["effect"].abs().sort_values(ascending=False).index)[:3]

        def named(term: str, aliases: object) -> str:
            two = [
                a.lstrip("+")
                for a in str(aliases).split("; ")
                if a.count(":") == 1 and a[0] in "+-"
            ]
            return f"{term} (= {' = '.join(two)})" if ":" in term and two else term

        aliases = top["aliases"] if "aliases" in top else [""] * len(top)
        listed = ", ".join(
            f"{named(t, a)} {e:+.3g}{u}"
            for t, a, e in zip(top["term"], aliases, top["effect"], strict=True)
        )
        text = f"Largest effects on {response}: {listed}"
        verdict = _read_json(primary / "verdict.json")
        if verdict is not None:
            active = verdict.get("active") or []
            rule = verdict.get("rule")
            text += f"; active by the {rule} rule: {', '.join(active) or 'none'}"
            lenth = _read_json(primary / "lenth.json") or {}
            if verdict.get("sparsity_fails"):
                text += (
                    f" (Lenth ME {_num(lenth.get('me'), unit)} > every effect: "
                    "effect sparsity fails)"
                )
            flagged = [f["term"] for f in verdict.get("flagged_pooled_terms") or []]
            if flagged:
                text += f"; pooled but not noise: {', '.join(flagged)}"
        items.append(text + ".")
        comparison = _read_csv(out_dir / TABLE3_COMPARISON_FILE)
        reference = study.get("reference") == REFERENCE_NAME and response == TABLE3_RESPONSE
        if reference and comparison is not None:
            same = comparison["same_sign"].fillna(False)
            mains = comparison["term"][same & (comparison["term"].str.len() == 1)]
            agreement = _read_json(out_dir / TABLE3_AGREEMENT_FILE)
            text = (
                f"Signs as in the paper's Table 3: {int(same.sum())} of {len(comparison)} "
                f"effects; main effects agreeing: {', '.join(mains) or 'none'}"
            )
            if agreement:
                text += (
                    f"; per run r = {_num(agreement.get('pearson_r'))}, RMSE "
                    f"{_num(agreement.get('rmse_N'), 'N')}"
                )
            items.append(text + ".")
    surface = _read_json(primary / "response_surface.json")
    if surface is not None and "canonical" in surface:
        c = surface["canonical"]
        units = surface.get("units") or {}
        unit = surface.get("response_unit")

        def point(values: dict[str, Any]) -> str:
            return ", ".join(f"{k} = {_num(v, units.get(k))}" for k, v in values.items())

        text = f"Response surface of {response}: {c['nature']}"
        if c.get("stationary_response") is not None:
            text += (
                f" at {point(c['stationary_natural'])} ({_num(c['stationary_response'], unit)}, "
                + ("inside" if c.get("stationary_inside_region") else "outside")
                + " the region)"
            )
        text += (
            f"; lowest in the region {_num(c['region_minimum']['response'], unit)} at "
            f"{point(c['region_minimum']['natural'])}."
        )
        items.append(text)
    optimum = desirability_key(out_dir)
    return [*items, optimum] if optimum else items


def key_line(out_dir: Path) -> str:
    """:func:`key_results` without the run count, on one line (for the terminal)."""
    items = key_results(out_dir)
    return " ".join(items[1:])


def _key_results(out_dir: Path) -> str:
    """A few lines an engineer reads first: runs done, criteria, largest effects."""
    items = key_results(out_dir)
    return "<ul>" + "".join(f"<li>{html.escape(i)}</li>" for i in items) + "</ul>"


def _kept_timeseries(out_dir: Path) -> str:
    """Links to ``timeseries/<run_id>.csv`` of the runs a study keeps (none: nothing)."""
    path = out_dir / "timeseries" / "index.json"
    if not path.is_file():
        return ""
    try:
        index = json.loads(path.read_text(encoding="utf-8"))
        kept = dict(index.get("runs") or {})
        not_kept = dict(index.get("not_kept") or {})
        response = str(index.get("response"))
    except (OSError, ValueError, AttributeError, TypeError):
        return "<h2>Time series</h2><p>timeseries/index.json cannot be read.</p>"
    items = []
    for run_id, entry in kept.items():
        value = entry.get(response)
        shown = f", {response} = {value:.4g}" if isinstance(value, (int, float)) else ""
        link = html.escape(f"timeseries/{entry.get('file', f'{run_id}.csv')}", quote=True)
        why = html.escape("; ".join(entry.get("why") or []))
        items.append(
            f'<li><a href="{link}">{html.escape(run_id)}</a> ({why}{html.escape(shown)})</li>'
        )
    items += [
        f"<li>{html.escape(run_id)}: not kept, {html.escape(str(reason))}</li>"
        for run_id, reason in not_kept.items()
    ]
    return (
        "<h2>Time series</h2><p>Kept by <code>keep_timeseries</code> (simulated again after "
        "the batch with the same inputs; CSV, one row per time step):</p>"
        f"<ul>{''.join(items)}</ul>"
    )


def build_report(out_dir: Path) -> Path:
    """Write ``out_dir/report.html`` from the files of the results folder.

    Raises
    ------
    InputError
        When ``out_dir`` is not a results folder.
    """
    lock = read_lock(out_dir)
    study = lock["study"]
    design = _read_csv(out_dir / DESIGN_FILE)
    runs = _read_csv(out_dir / RUNS_FILE)
    sections = [
        f"<h1>{html.escape(study['name'])}</h1>",
        f'<p class="meta">Report built {datetime.now(UTC):%Y-%m-%d %H:%M} UTC from '
        f"{html.escape(str(out_dir))}.</p>",
        "<h2>Study</h2>" + _summary(lock, runs),
        "<h2>Model parameters</h2>" + _parameters(lock),
    ]
    if design is not None:
        sections.append("<h2>Design</h2>" + _table(design))
    if runs is not None:
        sections += [
            "<h2>Runs</h2>" + _table(runs.drop(columns=["error"], errors="ignore")),
            "<h2>Failed runs</h2>" + _failed(runs, out_dir),
            _kept_timeseries(out_dir),
            "<h2>Criteria</h2>" + _criteria(out_dir),
            _sweeps(runs, out_dir),
        ]
        responses = list(study["responses"])
        for response in responses:
            folder = analysis_dir(out_dir, response, responses)
            reference = study.get("reference") == REFERENCE_NAME and response == TABLE3_RESPONSE
            sections.append(_analysis(folder, response, reference, out_dir))
        sections.append(desirability_section(out_dir))
        # after the analyses: the key results read the Table 3 agreement they write
        sections.insert(3, "<h2>Key results</h2>" + _key_results(out_dir))
    return write_page(out_dir, f"{study['name']} — panto_doe report", sections)
