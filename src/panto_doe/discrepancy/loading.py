"""Reading an experiment file: the YAML, its ``kind:`` (:data:`~panto_doe.discrepancy.kinds.
EXPERIMENT_KINDS`), the kind's own schema and the ``candidates:`` every kind has.

An experiment file names the kind of measurement, its record(s) and the base model; each
kind's fields are described by its loader (rig and line tests:
:mod:`panto_doe.discrepancy.experiment`; driven: :mod:`panto_doe.discrepancy.driven`).
Every error is an :class:`panto_doe.errors.InputError` naming file, field (with its line in
the file, or the line and column of a measurement CSV), value and what is allowed.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

from panto_doe.discrepancy.candidates import check_candidates
from panto_doe.discrepancy.experiment_file import field_error, mapping
from panto_doe.discrepancy.kind import KindExperiment
from panto_doe.discrepancy.kinds import EXPERIMENT_KINDS
from panto_doe.errors import InputError
from panto_doe.yamlsource import load_yaml


def load_experiment(path: str | Path) -> KindExperiment:
    """Read and validate an experiment YAML; raise InputError on any bad field, with the
    line of that field in the file (or the line and column of a measurement CSV)."""

    path = Path(path)
    source = load_yaml(path)
    try:
        return _experiment(path, source.data)
    except InputError as error:
        if error.file != source.file or error.line is not None or error.field is None:
            raise
        raise InputError(
            error.message,
            file=error.file,
            line=source.line_of(_field_path(error.field)),
            field=error.field,
            value=error.value,
            allowed=error.allowed,
        ) from None


def _field_path(name: str) -> tuple[str | int, ...]:
    """``runs[0].speed_kmh`` → ``("runs", 0, "speed_kmh")`` (a YAML node path)."""
    path: list[str | int] = []
    for part in re.split(r"\.|(?=\[)", name):
        index = re.fullmatch(r"\[(\d+)\]", part)
        path.append(int(index.group(1)) if index else part)
    return tuple(p for p in path if p != "")


def _experiment(path: Path, raw: object) -> KindExperiment:
    """Validate the parsed document of the experiment file ``path`` by its kind's loader;
    ``candidates:`` (the effects to search, every kind) is checked against the kind's
    candidate effects."""
    raw = dict(mapping(path, "(top level)", raw))
    candidates = raw.pop("candidates", None)
    kind = raw.get("kind")
    if not isinstance(kind, str) or kind not in EXPERIMENT_KINDS:
        allowed = ", ".join(EXPERIMENT_KINDS)
        raise field_error(path, "kind", kind, "unknown kind of measurement", allowed)
    exp = EXPERIMENT_KINDS[kind].load(path, raw)
    return dataclasses.replace(exp, candidates=check_candidates(path, kind, candidates))
