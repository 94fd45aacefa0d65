"""Shared set-up of the study tests: the helpers in ``study_helpers`` importable (the suite runs
with --import-mode=importlib, which does not put test folders on ``sys.path``)."""

from __future__ import annotations

import sys
from pathlib import Path

HELPERS_DIR = str(Path(__file__).resolve().parent)
if HELPERS_DIR not in sys.path:
    sys.path.insert(0, HELPERS_DIR)
