"""Field declarations of parameter groups: bounds as dataclass metadata, checked on load.

Every group of a parameter set (a pantograph's, a catenary kind's) is a frozen dataclass whose
fields carry their unit in the name and their bounds here; :mod:`panto_doe.model.parameters`
validates values against them. Kept apart so that component modules can declare their
parameters without importing the loader.
"""

from __future__ import annotations

from dataclasses import MISSING, field
from typing import Any


def nonneg(default: Any = MISSING) -> Any:
    """A finite number >= 0 (``default``: the value of a field a caller may leave out; a
    parameter set gives every field all the same)."""
    return field(default=default, metadata={"min": 0.0, "strict": False})


def positive(default: Any = MISSING) -> Any:
    """A finite number > 0 (``default`` as for :func:`nonneg`)."""
    return field(default=default, metadata={"min": 0.0, "strict": True})


def any_sign() -> Any:
    """Any finite number."""
    return field(metadata={})


def positive_list() -> Any:
    """A non-empty list of finite numbers > 0 (checks of order or range: the kind's own)."""
    return field(metadata={"min": 0.0, "strict": True, "list": True})


def nonneg_list() -> Any:
    """A non-empty list of finite numbers >= 0."""
    return field(metadata={"min": 0.0, "strict": False, "list": True})
