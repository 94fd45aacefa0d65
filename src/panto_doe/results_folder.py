"""The layout of a results folder: the names of the files the stages hand each other.

The study stages write these files and the report reads them; both import the names from
here, so the report needs nothing of the study package (``study/output_files.py`` lists every
file for clearing a folder).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from panto_doe.errors import InputError

LOCK_FILE = "study.lock.yaml"
LOCK_FORMAT = 1
DESIGN_FILE = "design.csv"
DESIGN_CODED_FILE = "design_coded.csv"
RUNS_FILE = "runs.csv"
#: The current-collection criteria of every finished run (written with the run table).
CRITERIA_FILE = "criteria.csv"
REPORT_FILE = "report.html"
FIGURES_DIR = "figures"
CACHE_DIR = "cache"
ANALYSIS_DIR = "analysis"
ANALYSIS_ERRORS_FILE = "analysis_errors.txt"
#: The paper's Table 3 compared with the study (written by the analysis stage).
TABLE3_COMPARISON_FILE = "table3_comparison.csv"
TABLE3_RUNS_FILE = "table3_runs.csv"
TABLE3_AGREEMENT_FILE = "table3_agreement.json"
#: Response-surface optimisation (written by the analysis stage): the ridges of each
#: response (in its analysis folder) and the desirability optimum (in the folder itself).
RIDGE_FILE = "ridge.csv"
DESIRABILITY_FILE = "desirability.json"


def analysis_dir(out_dir: Path, response: str, responses: list[str]) -> Path:
    """Where the analysis of ``response`` goes: the folder itself for the first response,
    ``analysis/<response>/`` for the others."""
    return out_dir if response == responses[0] else out_dir / ANALYSIS_DIR / response


def read_lock(results_dir: Path) -> dict[str, Any]:
    """Read the lock of a results folder (InputError when the folder has none)."""
    path = results_dir / LOCK_FILE
    if not path.is_file():
        raise InputError(
            f"not a results folder (no {LOCK_FILE})",
            file=str(results_dir),
            allowed="a folder written by 'panto-doe run' or 'panto-doe design'",
        )
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as error:
        raise InputError(f"unreadable lock file: {error}", file=str(path)) from None
    if not isinstance(document, dict) or document.get("lock_format") != LOCK_FORMAT:
        raise InputError(
            "unknown lock format", file=str(path), allowed=f"lock_format: {LOCK_FORMAT}"
        )
    return document
