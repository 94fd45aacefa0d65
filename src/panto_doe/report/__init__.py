"""Reports: criteria, figures and the self-contained HTML report of a results folder.

The names below are imported on first use (PEP 562): the study's analysis stage uses
:mod:`panto_doe.report.reference` without loading matplotlib with the HTML report.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["build_report", "key_line", "key_results"]


def __getattr__(name: str) -> Any:
    """Import an exported name of :mod:`panto_doe.report.html` on first use."""
    if name not in __all__:
        raise AttributeError(f"module 'panto_doe.report' has no attribute {name!r}")
    value = getattr(importlib.import_module("panto_doe.report.html"), name)
    globals()[name] = value
    return value
