"""The base of every validated input block (study files, design options).

Unknown keys are refused (``extra='forbid'``), numbers must be finite and types are not
converted (``strict``: a YAML ``"220"`` is not a number).
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict

#: Names of factors and cases: a letter, then letters, digits and underscores.
NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_]*$"


class StrictModel(BaseModel):
    """Base of every input block: unknown keys refused, no coercion, finite numbers only."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)
