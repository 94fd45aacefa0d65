"""``study.lock.yaml``: everything needed to rebuild a report or rerun a study exactly.

The lock holds the resolved study (every default filled in), the study file's SHA-256, the
parameter set with values and sources, the speeds, the design seed and builder details, and
the versions of the packages that made the results.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import platform
from pathlib import Path
from typing import Any

import yaml

from panto_doe.io import atomic_write_text
from panto_doe.results_folder import LOCK_FILE, LOCK_FORMAT
from panto_doe.study.binding import DesignTable
from panto_doe.study.checks import speeds_of
from panto_doe.study.loading import LoadedStudy, load_parameters

#: Packages whose versions are recorded with the results.
RECORDED_PACKAGES = (
    "panto_doe",
    "exudyn",
    "numpy",
    "scipy",
    "pandas",
    "matplotlib",
    "pydoe",
    "statsmodels",
    "pydantic",
    "PyYAML",
    "dask",
    "distributed",
)


def package_versions() -> dict[str, str]:
    """Installed versions of :data:`RECORDED_PACKAGES` and of Python."""
    versions = {"python": platform.python_version()}
    for package in RECORDED_PACKAGES:
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            versions[package] = "not installed"
    return versions


def _plain(value: Any) -> Any:
    """Convert numpy scalars, tuples and mappings to YAML-safe Python values."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "item") and callable(value.item):
        return value.item()
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return str(value)


def _corner_and_step_band_hz(loaded: LoadedStudy, catenary_kind: str) -> tuple[float, float]:
    """The band every run reads [Hz] and the band whose verified step its line takes
    (``CatenaryKind.step_band_hz``)."""
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.catenary import CATENARY_KINDS
    from panto_doe.model.run import DEFAULT_LOWPASS_HZ

    run = loaded.study.run
    corner = DEFAULT_LOWPASS_HZ if run.lowpass_hz is None else float(run.lowpass_hz)
    trailing = tuple(run.trailing_pantographs_m)
    return corner, CATENARY_KINDS[catenary_kind].step_band_hz(corner, trailing)


def statistics_band(loaded: LoadedStudy, catenary_kind: str) -> dict[str, Any]:
    """What every run of the study reads: the band in words, its corner [Hz], the solver
    step [s] and the step verified for the line and that band."""
    from panto_doe.model.time_steps import band_words, verified_step_s  # deferred: as above

    corner, step_band = _corner_and_step_band_hz(loaded, catenary_kind)
    verified = verified_step_s(catenary_kind, step_band)
    step = loaded.study.run.time_step_s
    return {
        "band": band_words(corner),
        "lowpass_hz": corner,
        "time_step_s": verified if step is None else float(step),
        "verified_time_step_s": verified,
    }


def step_warning(loaded: LoadedStudy, catenary_kind: str) -> str | None:
    """One line when the study's step is coarser than the one verified for its band."""
    from panto_doe.model.time_steps import coarse_step_message  # deferred: as above

    corner, step_band = _corner_and_step_band_hz(loaded, catenary_kind)
    step = loaded.study.run.time_step_s
    return coarse_step_message(catenary_kind, corner, step, step_band)


def lock_document(loaded: LoadedStudy, table: DesignTable) -> dict[str, Any]:
    """The content of ``study.lock.yaml`` for a study and its design."""
    parameters = load_parameters(loaded.parameter_set)
    values = parameters.to_dict()
    return {
        "lock_format": LOCK_FORMAT,
        "study_file": str(loaded.file),
        "study_sha256": hashlib.sha256(loaded.file.read_bytes()).hexdigest()
        if loaded.file.is_file()
        else None,
        "study": loaded.study.model_dump(mode="json"),
        "command_line": loaded.command_line or None,
        "design_options": loaded.options.model_dump(mode="json"),
        "parameter_set": {
            "reference": loaded.parameter_set,
            "name": parameters.name,
            "description": parameters.description,
            "values": values,
            "sources": {path: parameters.source(path) for path in values},
        },
        "speeds_kmh": speeds_of(loaded.study),
        "statistics": statistics_band(loaded, parameters.catenary_kind),
        "seed": loaded.study.design.seed,
        "design": {"n_runs": len(table.natural), "info": _plain(table.info)},
        "versions": package_versions(),
    }


def write_lock(out_dir: Path, document: dict[str, Any]) -> Path:
    """Write ``study.lock.yaml`` atomically."""
    text = yaml.safe_dump(_plain(document), sort_keys=False, allow_unicode=True, width=100)
    return atomic_write_text(out_dir / LOCK_FILE, text)
