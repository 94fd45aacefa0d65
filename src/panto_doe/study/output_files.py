"""Which files of a results folder panto-doe writes, and clearing them for another study.

A results folder belongs to one study (the name in its ``study.lock.yaml``). Running another
study into it is refused unless ``--force``; then :func:`clear_study_files` deletes the files
listed here — and nothing else: a file panto-doe does not write (a user's notes, a figure
dropped into ``figures/``) stays, and is named in the message.
"""

from __future__ import annotations

import fnmatch
import re
from dataclasses import dataclass, field
from pathlib import Path

from panto_doe.results_folder import (
    ANALYSIS_DIR,
    ANALYSIS_ERRORS_FILE,
    CACHE_DIR,
    CRITERIA_FILE,
    DESIGN_CODED_FILE,
    DESIGN_FILE,
    DESIRABILITY_FILE,
    FIGURES_DIR,
    LOCK_FILE,
    REPORT_FILE,
    RIDGE_FILE,
    RUNS_FILE,
    TABLE3_AGREEMENT_FILE,
    TABLE3_COMPARISON_FILE,
    TABLE3_RUNS_FILE,
)
from panto_doe.study.owner import OWNER_FILE
from panto_doe.study.timeseries import TIMESERIES_DIR, TIMESERIES_FILES

_FIGURE_FORMATS = ("png", "svg")
#: Written in the folder itself and in ``analysis/<response>/`` (doe.analysis.write_analysis,
#: study.analysis), as glob patterns.
ANALYSIS_FILES = (
    "effects.csv",
    "effects.parquet",  # the .parquet copies: only when pyarrow is installed (io.write_table)
    "anova.parquet",
    "verdicts.parquet",
    "lenth.json",
    "anova.csv",
    "coefficients.csv",
    "summary.json",
    "response_surface_coefficients.csv",
    "response_surface_anova.csv",
    "response_surface.json",
    RIDGE_FILE,
    "sensitivity.csv",
    "sensitivity_s2.csv",  # a Sobol' sample with second order (study.analysis)
    "verdicts.csv",
    "verdict.json",
    "alias_structure.csv",
    ANALYSIS_ERRORS_FILE,
    *(
        f"{stem}.{fmt}"
        for stem in (
            "half_normal",
            "pareto",
            "main_effects",
            "interactions",
            "residuals",
            "response_surface_residuals",
            "contour_*",
        )
        for fmt in _FIGURE_FORMATS
    ),
)
#: Written in the folder itself only (pipeline, report).
STUDY_FILES = (
    LOCK_FILE,
    DESIGN_FILE,
    DESIGN_CODED_FILE,
    RUNS_FILE,
    CRITERIA_FILE,
    "design.parquet",
    "design_coded.parquet",
    "runs.parquet",
    REPORT_FILE,
    TABLE3_COMPARISON_FILE,
    TABLE3_RUNS_FILE,
    TABLE3_AGREEMENT_FILE,
    DESIRABILITY_FILE,
)
#: Written by the report in ``figures/``.
REPORT_FIGURES = tuple(
    f"{stem}.{fmt}"
    for stem in ("speed_sweep", "sigma_ratio", "table3", "table3_runs", "sensitivity_*", "ridge_*")
    for fmt in _FIGURE_FORMATS
)
#: Cache entries: sha256 hex key + .json (doe.cache).
_CACHE_ENTRY = re.compile(r"[0-9a-f]{64}\.json")


def _ours(name: str, patterns: tuple[str, ...]) -> bool:
    """A name matches a pattern, or is the temporary file of an atomic write of one
    (``.NAME.XXXX.tmp``, left behind when a process died mid-write)."""
    if name.startswith(".") and name.endswith(".tmp"):
        name = name[1:].rsplit(".", 2)[0]
    return any(fnmatch.fnmatchcase(name, pattern) for pattern in patterns)


@dataclass
class Cleared:
    """What :func:`clear_study_files` did: files removed, files left (not panto-doe's)."""

    removed: list[Path] = field(default_factory=list)
    kept: list[Path] = field(default_factory=list)


def _clear(folder: Path, patterns: tuple[str, ...], cleared: Cleared) -> None:
    if not folder.is_dir():
        return
    for path in sorted(folder.iterdir()):
        if path.is_dir():
            continue  # subfolders are walked by the caller, if they are ours
        (cleared.removed if _ours(path.name, patterns) else cleared.kept).append(path)


def clear_study_files(out_dir: Path) -> Cleared:
    """Delete the files a study wrote into ``out_dir`` (not the owner file); empty
    subfolders panto-doe made go too."""
    cleared = Cleared()
    top_patterns = STUDY_FILES + ANALYSIS_FILES
    for path in sorted(out_dir.iterdir()):
        if path.is_file() or path.is_symlink():
            if path.name == OWNER_FILE:
                continue
            (cleared.removed if _ours(path.name, top_patterns) else cleared.kept).append(path)
        elif path.name == FIGURES_DIR:
            _clear(path, REPORT_FIGURES, cleared)
        elif path.name == TIMESERIES_DIR:
            _clear(path, TIMESERIES_FILES, cleared)
        elif path.name == ANALYSIS_DIR:
            for response_dir in sorted(path.iterdir()):
                if response_dir.is_dir():
                    _clear(response_dir, ANALYSIS_FILES, cleared)
                else:
                    cleared.kept.append(response_dir)
        elif path.name == CACHE_DIR:
            for entry in sorted(path.iterdir()):
                ours = _CACHE_ENTRY.fullmatch(entry.name) or (
                    entry.name.startswith(".") and entry.name.endswith(".tmp")
                )
                (cleared.removed if ours and entry.is_file() else cleared.kept).append(entry)
        else:
            cleared.kept.append(path)
    for path in cleared.removed:
        path.unlink(missing_ok=True)
    analysis = out_dir / ANALYSIS_DIR
    folders = [*(analysis.iterdir() if analysis.is_dir() else []), analysis]
    for folder in [*folders, out_dir / FIGURES_DIR, out_dir / TIMESERIES_DIR, out_dir / CACHE_DIR]:
        try:
            folder.rmdir()  # only when empty
        except OSError:
            pass
    return cleared


__all__ = ["Cleared", "clear_study_files"]
