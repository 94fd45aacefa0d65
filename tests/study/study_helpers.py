"""Helpers shared by the study-file tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from panto_doe.errors import InputError
from panto_doe.study import validate


def line_of(text: str, needle: str) -> int:
    """1-based number of the first line of ``text`` holding ``needle``."""
    for number, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return number
    raise AssertionError(f"{needle!r} not in the study text")


def assert_refused(path: Path, text: str, field: str | None, marker: str) -> InputError:
    """Write ``text`` to ``path`` and check that validating it gives one InputError at the
    line holding ``marker``, naming ``field`` and what is allowed."""
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        validate(path)
    error = caught.value
    assert error.file == str(path)
    assert error.line == line_of(text, marker), str(error)
    assert error.field == field, str(error)
    message = str(error)
    assert message.startswith(f"{path}:{error.line}")
    if field is not None:
        assert error.allowed, f"no 'allowed' text in: {message}"
    return error
