"""The candidate effects of each kind of measurement, and an experiment file's choice of them.

An experiment searches every candidate of its kind (the kind's own, declared by its
:class:`~panto_doe.discrepancy.kind.ExperimentKind`, and the measurement-chain effects of
:mod:`panto_doe.discrepancy.measurement`) unless it names the ones to try::

    candidates: [friction, viscous_damping, sensor_delay]

:func:`check_candidates` refuses an unknown name there before any fit, naming the file, the
field, the value and the names allowed for the kind; ``panto-doe list effects`` prints them.
"""

from __future__ import annotations

from pathlib import Path

from panto_doe.discrepancy.effects import Effect
from panto_doe.discrepancy.kinds import EXPERIMENT_KINDS
from panto_doe.discrepancy.measurement import measurement_effects
from panto_doe.errors import InputError, nearest

#: Kinds of measurement, in the order they are listed.
KINDS = tuple(EXPERIMENT_KINDS)
#: The dominant period and sensed mass the measurement effects are listed with (they set
#: bounds only; a kind whose force sensors carry a mass, a line test's load cells with their
#: strip, has ``sensor_inertia``).
_UNIT_PERIOD_S = 1.0


def candidate_effects(kind: str) -> tuple[Effect, ...]:
    """Every candidate effect an experiment of ``kind`` may search (bounds are those of a
    unit record: the workflow scales them to the record)."""
    own = EXPERIMENT_KINDS[kind]
    sensed_mass_kg = 1.0 if own.senses_mass else None
    return own.candidates() + measurement_effects((kind,), _UNIT_PERIOD_S, sensed_mass_kg)


def candidate_names(kind: str) -> tuple[str, ...]:
    """The names ``candidates:`` may give for ``kind``."""
    return tuple(e.name for e in candidate_effects(kind))


def check_candidates(path: Path, kind: str, value: object) -> tuple[str, ...]:
    """The ``candidates:`` of the experiment file ``path``: () when absent (every candidate
    of the kind), else the names, each once and each a candidate of ``kind``."""
    if value is None:
        return ()
    allowed = candidate_names(kind)
    listing = f"a list of effect names of kind {kind}: " + ", ".join(allowed)
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise InputError(
            "must be a non-empty list of effect names",
            file=str(path),
            field="candidates",
            value=value,
            allowed=listing,
        )
    for index, name in enumerate(value):
        if name not in allowed:
            guess = nearest(name, list(allowed))
            raise InputError(
                f"no candidate effect of that name for kind {kind}"
                + (f"; did you mean '{guess}'?" if guess else ""),
                file=str(path),
                field=f"candidates[{index}]",
                value=name,
                allowed=listing,
            )
        if name in value[:index]:
            raise InputError(
                "named twice",
                file=str(path),
                field=f"candidates[{index}]",
                value=name,
                allowed="each effect once",
            )
    return tuple(value)


def restrict(library: tuple[Effect, ...], names: tuple[str, ...]) -> tuple[Effect, ...]:
    """The effects of ``library`` that ``names`` lists (all of them when ``names`` is ())."""
    return tuple(e for e in library if not names or e.name in names)


def effect_rows() -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
    """``panto-doe list effects``: one row per effect name, with the kinds it is a
    candidate of, its parameters and what it is (a kind's own description where kinds
    differ is shown for the first kind)."""
    found: dict[str, tuple[list[str], Effect]] = {}
    for kind in KINDS:
        for e in candidate_effects(kind):
            found.setdefault(e.name, ([], e))[0].append(kind)
    rows = [
        (name, ", ".join(kinds), ", ".join(e.names), e.description)
        for name, (kinds, e) in found.items()
    ]
    return ("effect", "kinds", "parameters", "description"), rows
