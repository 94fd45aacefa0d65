"""Study files and the pipeline behind the ``panto-doe`` commands.

The functions carry the names of the commands: :func:`validate`, :func:`design`,
:func:`run`, :func:`report`, :func:`simulate`, :func:`analyze` (``discrepancy`` is
:func:`panto_doe.discrepancy.run_discrepancy`, called by the CLI);
:func:`load_study` reads and checks a study file.

Each name is imported from its submodule on first use (PEP 562), so a command loads only
what it needs: ``panto-doe simulate`` does not import the study-file schema or the pipeline.
"""

from __future__ import annotations

import importlib
from typing import Any

#: Public name → the submodule defining it.
_SOURCES = {
    "LoadedStudy": "loading",
    "load_study": "loading",
    "parse_study": "loading",
    "RunSummary": "pipeline",
    "design": "pipeline",
    "report": "pipeline",
    "run": "pipeline",
    "validate": "pipeline",
    "analyze": "tools",
    "parse_assignments": "tools",
    "simulate": "tools",
}

__all__ = sorted(_SOURCES)


def __getattr__(name: str) -> Any:
    """Import the submodule that defines ``name`` and return it from there."""
    if name not in _SOURCES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f"{__name__}.{_SOURCES[name]}"), name)


def __dir__() -> list[str]:
    return sorted([*globals(), *_SOURCES])
