"""Artefacts of one discrepancy run: JSON, corrected model YAML, figures, HTML report."""

from __future__ import annotations

import html
import io
from pathlib import Path

import numpy as np
import yaml
from matplotlib.figure import Figure

from panto_doe.discrepancy import measurement
from panto_doe.discrepancy.effects import MEASUREMENT
from panto_doe.discrepancy.intervals import MAX_CORRELATION
from panto_doe.io import atomic_write_bytes, atomic_write_text
from panto_doe.report.page import image, write_page
from panto_doe.units import simplified, split_unit

FIGURES = ("comparison.png", "residual_fingerprint.png", "candidate_ranking.png")


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    return buf.getvalue()


def comparison_figure(curves: list[dict], out: Path) -> Path:
    """Measured vs base vs corrected; one panel per channel.

    ``curves``: dicts with ``title, x, xlabel, ylabel, measured, base, corrected``.
    """
    fig = Figure(figsize=(8, 3.2 * len(curves)), layout="constrained")
    axes = fig.subplots(len(curves), 1, squeeze=False)
    for ax, c in zip(axes[:, 0], curves, strict=True):
        ax.plot(c["x"], c["measured"], ".", ms=1.5, color="0.4", label="measured")
        ax.plot(c["x"], c["base"], "-", lw=1.0, color="tab:red", label="base model")
        ax.plot(c["x"], c["corrected"], "-", lw=1.0, color="tab:blue", label="corrected model")
        ax.set(title=c["title"], xlabel=c["xlabel"], ylabel=c["ylabel"])
        ax.legend(loc="best", fontsize=8)
    return atomic_write_bytes(out, _png(fig))


def break_at_restarts(t: np.ndarray, *ys: np.ndarray) -> tuple[np.ndarray, ...]:
    """``t`` and ``ys`` with NaN inserted where time starts again (a record's channels —
    a line test's speeds and strips — are concatenated): a plot then breaks its line there
    instead of drawing back across the record."""
    breaks = np.flatnonzero(np.diff(t) <= 0) + 1
    return tuple(np.insert(np.asarray(v, float), breaks, np.nan) for v in (t, *ys))


def fingerprint_figure(
    t: np.ndarray, base_res: np.ndarray, corr_res: np.ndarray, unit: str, out: Path
) -> Path:
    """Residuals before/after against time and their amplitude spectra."""
    fig = Figure(figsize=(8, 6), layout="constrained")
    a1, a2 = fig.subplots(2, 1)
    t_plot, base_plot, corr_plot = break_at_restarts(t, base_res, corr_res)
    a1.plot(t_plot, base_plot, lw=0.8, color="tab:red", label="measured − base")
    a1.plot(t_plot, corr_plot, lw=0.8, color="tab:blue", label="measured − corrected")
    a1.set(xlabel="time [s]", ylabel=f"residual [{unit}]", title="residual")
    a1.legend(fontsize=8)
    dt = float(np.median(np.diff(t)))
    for res, color in ((base_res, "tab:red"), (corr_res, "tab:blue")):
        spec = np.abs(np.fft.rfft((res - res.mean()) * np.hanning(res.size))) * 2 / res.size
        a2.semilogy(np.fft.rfftfreq(res.size, dt)[1:], spec[1:] + 1e-30, lw=0.8, color=color)
    a2.set(xlabel="frequency [Hz]", ylabel=f"amplitude [{unit}]", title="residual spectrum")
    return atomic_write_bytes(out, _png(fig))


def ranking_figure(candidates: list[dict], margin: float, out: Path) -> Path:
    """ΔBIC of every candidate (symlog), with the naming margin."""
    ranked = [c for c in candidates if c["delta_bic"] is not None]
    ranked.sort(key=lambda c: c["delta_bic"])
    fig = Figure(figsize=(8, 0.35 * len(ranked) + 1.5), layout="constrained")
    ax = fig.subplots()
    names = [c["name"] for c in ranked]
    values = [c["delta_bic"] for c in ranked]
    ax.barh(names, values, color=["tab:blue" if v <= -margin else "0.6" for v in values])
    ax.axvline(-margin, color="k", ls="--", lw=1, label=f"margin ΔBIC = −{margin:g}")
    ax.set_xscale("symlog", linthresh=10)
    ax.invert_yaxis()
    ax.set(xlabel="ΔBIC against nothing missing (effective samples)", title="candidate ranking")
    ax.legend(fontsize=8)
    return atomic_write_bytes(out, _png(fig))


def write_parameter_set(doc: dict, out: Path) -> Path:
    """A parameter-set YAML (the format of data/parameter_sets)."""
    return atomic_write_text(out, yaml.safe_dump(doc, sort_keys=False, width=100))


#: What a further measurement would separate two close candidates (either order).
SEPARATE = {
    frozenset({"friction", "viscous_damping"}): "a record at another speed amplitude: "
    "friction's force does not grow with the speed, viscous damping's does",
    frozenset({"friction", "quadratic_damping"}): "a record at another speed amplitude",
    frozenset({"viscous_damping", "quadratic_damping"}): "a record at another speed "
    "amplitude: C ẋ grows linearly, c2 ẋ|ẋ| quadratically",
    frozenset({"stiffness", "progressive_stiffness"}): "a record at another travel "
    "amplitude: a changed K scales with x, a cubic term with x³",
    frozenset({"end_stop", "progressive_stiffness"}): "a slow sweep through the whole travel: "
    "an end stop is a kink at S, hardening is smooth",
    frozenset({"preload", "stiffness"}): "a static record at two positions",
    frozenset({"preload", "friction"}): "a slow reversal: friction changes sign with the "
    "velocity, a preload does not",
}


def _sig(x, unit: str = "") -> str:
    if x is None:
        return "–"
    if isinstance(x, float | int | np.floating):
        text = f"{float(x):.4g}"
    else:
        text = str(x)
    return html.escape(f"{text} {unit}".strip())


def quantity(name: str, unit: str) -> tuple[str, str]:
    """A parameter as the record measures it: its name and unit, the name's SI suffix
    dropped when the record's unit is another (``mass_kg`` of a record in volts →
    ("mass", "s^2"), from V·s^2/V; a ratio like V/V has no unit)."""
    stem, own = split_unit(name)
    record = ("" if simplified(unit) == "1" else simplified(unit)) if unit else own
    if unit and own and record != own:
        return stem, record
    return name, record


def _values(values: dict, units: dict) -> str:
    shown = ((*quantity(k, units.get(k, "")), v) for k, v in values.items())
    return ", ".join(f"{name} = {_sig(v, unit)}" for name, unit, v in shown) or "–"


def _closed(before: float | None, after: float | None) -> str:
    """'gap closed 96 % (0.1 → 0.004)' ('' when it cannot be told)."""
    if before is None or after is None or not before > 0:
        return ""
    return f"gap closed {1 - after / before:.0%} ({before:.3g} → {after:.3g})"


def headline(summary: dict) -> list[str]:
    """The report's first lines: what is missing with its value and unit, the gap closed,
    and the held-out check (or that there was none)."""
    units = summary.get("parameter_units", {})
    verdict = summary["verdict"]
    named = summary.get("named_effect")
    if verdict == "explained" and named:
        first = f"Missing from the model: {named} — " + html.unescape(
            _values(summary.get("fitted", {}), units)
        )
    elif verdict == "unexplained":
        first = "Something is missing that no candidate effect explains"
    else:
        first = "Nothing missing: the model explains the record to its noise"
    lines = [first]
    closed = _closed(summary.get("gap_before"), summary.get("gap_after"))
    if closed and verdict == "explained":
        lines.append(f"This record: {closed}, NRMSE of the model error with the noise removed")
    v = summary.get("validation_gap")
    if v:
        lines.append(
            f"Held-out record: {_closed(v['before'], v['after']) or 'gap not closed'}; RMS error "
            f"{v['rms_before']:.3g} → {v['rms_after']:.3g} {v['unit']}"
        )
    else:
        lines.append("No held-out record to check the corrected model on")
    return lines


#: What the disagreement is not, when a sensor effect explains it, per kind.
MECHANISM = {
    "free_decay": "suspension",
    "force_displacement": "suspension",
    "line_test": "pantograph",
    "driven": "mechanism",
}


def _chain_text(fitted: dict[str, float]) -> str:
    """A sensor effect's fitted values in words (corner frequency and damping ratio of a
    low-pass)."""
    parts = []
    for name, value in fitted.items():
        if name in (measurement.LOWPASS, measurement.LOWPASS2):
            parts.append(f"corner {measurement.corner_hz(value):.4g} Hz (τ = {value:.4g} s)")
        elif name == measurement.LOWPASS2_DAMPING:
            parts.append(f"damping ratio {value:.4g}")
        elif name == measurement.DELAY:
            parts.append(f"delay {value * 1e3:.4g} ms")
        elif name == measurement.GAIN:
            parts.append(f"gain {value:.4g}")
        elif name == measurement.INERTIA:
            how = "under" if value > 0 else "over"
            parts.append(f"mass error {value:.4g} kg (the strip's inertia force {how}-corrected)")
    return ", ".join(parts)


def interval_text(entry: dict, units: dict) -> str:
    """One fitted parameter of ``discrepancy.json``'s ``parameters`` in plain text:
    ``friction_N = 0.3089 N (95 %: 0.3071 to 0.3107)``, "not identifiable" when so."""
    name, unit = quantity(entry["name"], units.get(entry["name"], entry["unit"]))
    lo, hi = entry["ci95"]
    text = f"{name} = {_sig(entry['value'], unit)} (95 %: {lo:.4g} to {hi:.4g})"
    return html.unescape(text) + ("" if entry["identifiable"] else " not identifiable")


def _unidentified(summary: dict, roles: tuple[str, ...]) -> list[dict]:
    return [
        e for e in summary.get("parameters", []) if e["role"] in roles and not e["identifiable"]
    ]


def _identifiability_clause(summary: dict) -> str:
    """'; not identifiable from this record: k3 (why); ...' for the named effect's and the
    declared refits' parameters the record does not identify ('' when it identifies all)."""
    weak = _unidentified(summary, ("effect", "refit"))
    if not weak:
        return ""
    why = "; ".join(f"{e['name']} ({e['why']})" for e in weak)
    return f"; not identifiable from this record: {why}"


def _fitted_text(summary: dict, units: dict) -> str:
    """The named effect's fitted values, with their 95 % intervals when computed."""
    if not summary.get("parameters"):
        return html.unescape(_values(summary["fitted"], units))
    return ", ".join(
        interval_text(e, units) for e in summary["parameters"] if e["role"] != "nuisance"
    )


def verdict_sentence(summary: dict) -> str:
    """The verdict in one sentence (plain text), with 4 significant digits and units."""
    units = summary.get("parameter_units", {})
    gap = (
        f"gap {summary['gap_before']:.4g} → {summary['gap_after']:.4g} of the measured range "
        f"(noise removed; raw {summary['gap_before_raw']:.4g} → {summary['gap_after_raw']:.4g})"
    )
    ranked = [c for c in summary["candidates"] if c["delta_bic"] is not None]
    if summary["verdict"] == "explained":
        best = ranked[0] if ranked else {"delta_bic": None}
        fitted = _fitted_text(summary, units)
        weak = _identifiability_clause(summary)
        if summary["category"] == MEASUREMENT:
            return (
                f"Explained by the measurement chain: {summary['named_effect']} — "
                f"{_chain_text(summary['fitted'])}; the disagreement is the sensor, not the "
                f"{MECHANISM.get(summary['kind'], 'mechanism')}{weak}; ΔBIC "
                f"{best['delta_bic']:.4g}; {gap}."
            )
        drift = "".join(
            f"; {k} drifted {d['relative_change']:+.2%} (within its ±{d['tolerance']:.0%} "
            "tolerance: parameter_drift)"
            for k, d in summary.get("parameter_drift", {}).items()
        )
        if _unidentified(summary, ("effect",)):
            return (
                f"Explained, but not with confidence: {summary['named_effect']} "
                f"({summary['category']}) fits best — fitted {fitted}{drift}{weak}; ΔBIC "
                f"{best['delta_bic']:.4g}; {gap}."
            )
        return (
            f"Explained: {summary['named_effect']} ({summary['category']}) is missing from the "
            f"base model — fitted {fitted}{drift}{weak}; ΔBIC {best['delta_bic']:.4g}; {gap}."
        )
    if summary["verdict"] == "unexplained":
        why = "; ".join(summary.get("notes", [])[:1]) or (
            f"no library effect closes 80 % of it (best {summary['best_candidate']}, closes "
            f"{summary['systematic_closure'] or 0:.0%})"
        )
        return f"Unexplained: the residual is structured and no effect is named — {why}; {gap}."
    return f"Nothing missing: no candidate pays ΔBIC ≤ −{summary['margins']['delta_bic']:g}; {gap}."


def _separations(candidates: list[dict], margin: float) -> list[str]:
    ranked = [c for c in candidates if c["delta_bic"] is not None]
    if len(ranked) < 2:
        return []
    best = ranked[0]
    out = []
    for other in ranked[1:]:
        if other["delta_bic"] - best["delta_bic"] >= margin:
            break
        pair = frozenset({best["name"], other["name"]})
        how = SEPARATE.get(pair, "a record of another amplitude or frequency content")
        out.append(
            f"{best['name']} and {other['name']} are within ΔBIC {margin:g} "
            f"({best['delta_bic']:.4g} against {other['delta_bic']:.4g}): {how}"
        )
    return out


def _identified_cell(entry: dict) -> str:
    """'yes', 'yes (correlated beyond 0.95 with K; narrow)' or 'no: why'."""
    if not entry["identifiable"]:
        return "no: " + html.escape(entry["why"])
    partners = entry.get("correlated_with")
    if not partners:
        return "yes"
    names = html.escape(", ".join(partners))
    return f"yes (correlated beyond {MAX_CORRELATION:g} with {names}; narrow)"


def parameter_tables(summary: dict) -> str:
    """HTML: the chosen explanation's fitted parameters with their 95 % intervals and
    identifiability, and their correlation matrix ('' when none were computed)."""
    entries = summary.get("parameters")
    if not entries:
        return ""
    units = summary.get("parameter_units", {})
    rows = "".join(
        f"<tr><td>{html.escape(e['name'])}</td><td>{e['role']}</td>"
        f"<td class=n>{_sig(e['value'])}</td><td class=n>{_sig(e['ci95'][0])}</td>"
        f"<td class=n>{_sig(e['ci95'][1])}</td>"
        f"<td>{html.escape(quantity(e['name'], units.get(e['name'], e['unit']))[1])}</td>"
        f"<td>{_identified_cell(e)}</td></tr>"
        for e in entries
    )
    corr = summary["parameter_correlation"]
    head = "".join(f"<th>{html.escape(n)}</th>" for n in corr["names"])
    matrix = "".join(
        f"<tr><th>{html.escape(n)}</th>"
        + "".join(f"<td class=n>{c:.3f}</td>" for c in row)
        + "</tr>"
        for n, row in zip(corr["names"], corr["matrix"], strict=True)
    )
    return (
        "<h2>Fitted parameters: 95 % intervals</h2>"
        f"<p>{html.escape(summary['interval_method'])}.</p>"
        "<table><tr><th>parameter</th><th>role</th><th>value</th><th>95 % low</th>"
        f"<th>95 % high</th><th>unit</th><th>identifiable</th></tr>{rows}</table>"
        f"<h2>Correlations of the fitted parameters</h2><table><tr><th></th>{head}</tr>"
        f"{matrix}</table>"
    )


def write_report(summary: dict, out_dir: Path) -> Path:
    """Self-contained ``report.html``: the headline (:func:`headline`), measured vs base vs
    corrected, the verdict in one sentence with its facts, the candidate table, the residual
    before/after and its spectrum, what would separate close candidates."""
    units = summary.get("parameter_units", {})
    rows = "".join(
        f"<tr><td>{html.escape(c['name'])}</td><td class=n>{_sig(c['delta_bic'])}</td>"
        f"<td class=n>{_sig(c['gap_after'])}</td><td class=n>{_sig(c.get('held_back_ratio'))}"
        f"</td><td>{_values(c['fitted'], units)}</td></tr>"
        for c in summary["candidates"]
    )
    titles = {
        "comparison.png": "Measured, base model and corrected model",
        "residual_fingerprint.png": "Residual before and after, and its spectrum",
        "candidate_ranking.png": "Candidates by ΔBIC",
    }
    images = {
        name: f"<h2>{titles[name]}</h2>" + image(out_dir / name, f"{titles[name]} ({name})")
        for name in FIGURES
        if (out_dir / name).is_file()
    }
    first = images.pop("comparison.png", "")
    imgs = "".join(images.values())
    head = "".join(f"<li>{html.escape(line)}</li>" for line in headline(summary))
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in summary.get("notes", []))
    seps = "".join(
        f"<li>{html.escape(t)}</li>"
        for t in _separations(summary["candidates"], summary["margins"]["delta_bic"])
    )
    facts = [("kind", summary["kind"]), ("experiment", Path(summary["experiment"]).name)]
    if "method" in summary:
        facts += [("method", f"{summary['method']} ({summary['method_reason']})")]
        facts += [("differentiator", summary["differentiator"])]
    if summary.get("input_interpolation"):
        hold = summary["input_interpolation"]
        facts.append(("force between samples", f"{hold['method']} ({hold['reason']})"))
    if summary.get("validation_gap"):
        v = summary["validation_gap"]
        facts.append(
            (
                "validation (held-out record)",
                f"gap {v['before']:.4g} → {v['after']:.4g} (raw {v['before_raw']:.4g} → "
                f"{v['after_raw']:.4g}; RMS {v['rms_before']:.4g} → {v['rms_after']:.4g} "
                f"{v['unit']})",
            )
        )
    if summary.get("base_refit"):
        facts.append(("base model refitted", _values(summary["base_refit"], units)))
    facts.append(("gap", summary["gap_definition"]))
    fact_rows = "".join(
        f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in facts
    )
    stem = html.escape(Path(summary["experiment"]).stem)
    separations = f"<h2>What would separate the close candidates</h2><ul>{seps}</ul>"
    sections = [
        f"<h1>Discrepancy: {stem}</h1>",
        f"<ul class=headline>{head}</ul>",
        first,
        "<h2>Verdict</h2>",
        f"<p class=verdict>{html.escape(verdict_sentence(summary))}</p>",
        f"<table class=summary>{fact_rows}</table>",
        parameter_tables(summary),
        f"<ul>{notes}</ul>",
        "<h2>Candidates</h2>",
        f"<p>Named only with ΔBIC ≤ −{summary['margins']['delta_bic']:g} (effective samples), "
        "a better prediction of held-back blocks (ratio &lt; 1) and ≥ "
        f"{summary['margins']['systematic_closure']:.0%} of the systematic gap closed.</p>",
        "<table class=summary><tr><th>candidate</th><th>ΔBIC</th><th>gap after</th>"
        f"<th>held-back RSS ratio</th><th>fitted</th></tr>{rows}</table>",
        separations if seps else "",
        imgs,
    ]
    return write_page(out_dir, f"Discrepancy — {stem}", sections)


def _fmt(x) -> str:
    if x is None:
        return "–"
    return f"{x:.4g}" if isinstance(x, float) else html.escape(str(x))
