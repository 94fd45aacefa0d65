"""Reports: criteria, figures and the self-contained HTML report of a results folder.

The names below are imported on first use (PEP 562): the study's analysis stage uses
:mod:`panto_doe.report.reference` without loading matplotlib with the HTML report.
"""

from __future__ import annotations

from panto_doe.lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__, {"panto_doe.report.html": ("build_report", "key_line", "key_results")}
)
