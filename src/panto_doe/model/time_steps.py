"""The statistics band of a run and the solver step verified for it.

Every standard that judges current collection (EN 50317 measurement, EN 50318 simulation,
EN 50367 acceptance) reads the contact force low-pass filtered 0–20 Hz; that is the default
band of every run (:data:`panto_doe.model.run.DEFAULT_LOWPASS_HZ`). The unfiltered band
(``lowpass_hz: 0``) is what Larsson & Drugge's σ read.

The default solver step depends on the band read and on the catenary kind: it is the coarsest
step whose statistics stay within 1 % of a quarter of it at every cell of
``benchmarks/convergence_defaults.py``. The measured table is one data file,
``data/verified_time_steps.yaml``, written by that script and read here; ``docs/time_steps.md``
shows it.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import yaml

from panto_doe import resources

STEP_FILE = "verified_time_steps.yaml"  # in the package data
#: The two bands a step is verified for: the 0–20 Hz band and the unfiltered force.
BANDS = ("filtered", "raw")
#: Corner [Hz] of the filtered band (EN 50317/50318/50367).
FILTERED_CORNER_HZ = 20.0


def band_corner_hz(band: str) -> float:
    """The low-pass corner [Hz] a band is verified at (0: unfiltered)."""
    return FILTERED_CORNER_HZ if band == "filtered" else 0.0


def band_of(corner_hz: float) -> str:
    """The verified band a low-pass corner falls in: a corner up to 20 Hz reads no more of the
    high-frequency step error than the 0–20 Hz band does; a higher corner, or none, is held to
    the unfiltered band's step."""
    return "filtered" if 0.0 < corner_hz <= FILTERED_CORNER_HZ else "raw"


def band_words(corner_hz: float) -> str:
    """The band in words, as results folders, reports and summaries state it."""
    return f"contact force 0–{corner_hz:g} Hz" if corner_hz > 0 else "unfiltered"


@cache
def step_table() -> dict[str, Any]:
    """The verified-step table (``data/verified_time_steps.yaml``), read once."""
    path = resources.data_dir() / STEP_FILE
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def verified_step_s(catenary_kind: str, corner_hz: float) -> float:
    """The verified (and default) solver step [s] of a catenary kind for a band."""
    return float(step_table()["kinds"][catenary_kind][band_of(corner_hz)]["time_step_s"])


def coarse_step_message(
    catenary_kind: str,
    corner_hz: float,
    time_step_s: float | None,
    step_band_hz: float | None = None,
) -> str | None:
    """One line when ``time_step_s`` is coarser than the step verified for the band read, or
    for ``step_band_hz`` when the line carries more (``CatenaryKind.step_band_hz``; None: no
    step set, the verified one is taken)."""
    if time_step_s is None:
        return None
    verified = verified_step_s(catenary_kind, corner_hz if step_band_hz is None else step_band_hz)
    if time_step_s <= verified * (1.0 + 1e-9):  # 1e-9: a step read back from text
        return None
    return (
        f"warning: time step {time_step_s:g} s is coarser than the {verified:g} s verified for "
        f"the {catenary_kind} line in the band read ({band_words(corner_hz)}); see "
        "docs/time_steps.md"
    )


def band_record(run: Any) -> dict[str, Any]:
    """What a run's statistics read, as results files state it beside the numbers: the band
    in words, its corner [Hz] and the solver step [s] (``run``: resolved conditions)."""
    return {
        "band": band_words(run.lowpass_hz),
        "lowpass_hz": float(run.lowpass_hz),
        "time_step_s": float(run.time_step_s),
    }
