"""Artefacts of one discrepancy run: JSON, corrected model YAML, figures, HTML report."""

from __future__ import annotations

import base64
import html
import io
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import yaml

from panto_doe.io import atomic_write_bytes, atomic_write_text

FIGURES = ("comparison.png", "residual_fingerprint.png", "candidate_ranking.png")


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def comparison_figure(curves: list[dict], out: Path) -> Path:
    """Measured vs base vs corrected; one panel per channel.

    ``curves``: dicts with ``title, x, xlabel, ylabel, measured, base, corrected``.
    """
    fig, axes = plt.subplots(len(curves), 1, figsize=(8, 3.2 * len(curves)), squeeze=False)
    for ax, c in zip(axes[:, 0], curves, strict=True):
        ax.plot(c["x"], c["measured"], ".", ms=1.5, color="0.4", label="measured")
        ax.plot(c["x"], c["base"], "-", lw=1.0, color="tab:red", label="base model")
        ax.plot(c["x"], c["corrected"], "-", lw=1.0, color="tab:blue", label="corrected model")
        ax.set(title=c["title"], xlabel=c["xlabel"], ylabel=c["ylabel"])
        ax.legend(loc="best", fontsize=8)
    return atomic_write_bytes(out, _png(fig))


def fingerprint_figure(
    t: np.ndarray, base_res: np.ndarray, corr_res: np.ndarray, unit: str, out: Path
) -> Path:
    """Residuals before/after against time and their amplitude spectra."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6))
    a1.plot(t, base_res, lw=0.8, color="tab:red", label="measured − base")
    a1.plot(t, corr_res, lw=0.8, color="tab:blue", label="measured − corrected")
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
    fig, ax = plt.subplots(figsize=(8, 0.35 * len(ranked) + 1.5))
    names = [c["name"] for c in ranked]
    values = [c["delta_bic"] for c in ranked]
    ax.barh(names, values, color=["tab:blue" if v <= -margin else "0.6" for v in values])
    ax.axvline(-margin, color="k", ls="--", lw=1, label=f"margin ΔBIC = −{margin:g}")
    ax.set_xscale("symlog", linthresh=10)
    ax.invert_yaxis()
    ax.set(xlabel="ΔBIC against nothing missing (effective samples)", title="candidate ranking")
    ax.legend(fontsize=8)
    return atomic_write_bytes(out, _png(fig))


def write_json(summary: dict, out: Path) -> Path:
    """``discrepancy.json`` (NaN/inf written as null)."""

    def clean(x):
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, list | tuple):
            return [clean(v) for v in x]
        if isinstance(x, float | np.floating):
            return float(x) if np.isfinite(x) else None
        if isinstance(x, np.integer):
            return int(x)
        return x

    return atomic_write_text(out, json.dumps(clean(summary), indent=2) + "\n")


def write_parameter_set(doc: dict, out: Path) -> Path:
    """A parameter-set YAML (the format of data/parameter_sets)."""
    return atomic_write_text(out, yaml.safe_dump(doc, sort_keys=False, width=100))


def write_report(summary: dict, out_dir: Path) -> Path:
    """Self-contained ``report.html`` with the verdict, the table and embedded figures."""
    rows = "".join(
        f"<tr><td>{html.escape(c['name'])}</td><td>{_fmt(c['delta_bic'])}</td>"
        f"<td>{_fmt(c['gap_after'])}</td><td>{html.escape(json.dumps(c['fitted']))}</td></tr>"
        for c in summary["candidates"]
    )
    imgs = "".join(
        f'<h3>{name}</h3><img alt="{name}" src="data:image/png;base64,'
        f'{base64.b64encode((out_dir / name).read_bytes()).decode()}"/>'
        for name in FIGURES
        if (out_dir / name).is_file()
    )
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in summary.get("notes", []))
    text = f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>discrepancy</title>
<style>body{{font-family:sans-serif;max-width:60em}}td,th{{border:1px solid #ccc;padding:2px 6px}}
table{{border-collapse:collapse}}img{{max-width:100%}}</style></head><body>
<h1>Discrepancy: {html.escape(summary["kind"])}</h1>
<p><b>Verdict:</b> {html.escape(summary["verdict"])} — named effect:
<b>{html.escape(str(summary["named_effect"]))}</b>
({html.escape(str(summary.get("category")))}); fitted
{html.escape(json.dumps(summary["fitted"]))}</p>
<p>Gap (NRMSE of the model error, white noise and sensor error removed) before
{_fmt(summary["gap_before"])}, after {_fmt(summary["gap_after"])}; raw NRMSE before
{_fmt(summary["gap_before_raw"])}, after {_fmt(summary["gap_after_raw"])};
systematic gap closed {_fmt(summary.get("systematic_closure"))};
margins: ΔBIC ≤ −{summary["margins"]["delta_bic"]:g},
closure ≥ {summary["margins"]["systematic_closure"]:g}.</p>
<ul>{notes}</ul>
<table><tr><th>candidate</th><th>ΔBIC</th><th>gap after</th><th>fitted</th></tr>{rows}</table>
{imgs}</body></html>"""
    return atomic_write_text(out_dir / "report.html", text)


def _fmt(x) -> str:
    if x is None:
        return "–"
    return f"{x:.4g}" if isinstance(x, float) else html.escape(str(x))
