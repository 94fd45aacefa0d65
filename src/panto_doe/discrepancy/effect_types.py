"""What a candidate effect declares (the registry's entry type), apart from the library
(:mod:`panto_doe.discrepancy.effects`) so that an effect can live in its own module."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

DRIFT = "drift"
MEASUREMENT = "measurement"


@dataclass(frozen=True)
class ParamSpec:
    """A fitted parameter: bounds of the fit, typical scale, physical range of the tests.

    ``off`` is the value at which the effect is absent, the start of "nothing missing"
    when the base model does not have the parameter (a sensor gain of 1).
    """

    name: str
    lower: float
    upper: float
    scale: float
    physical: tuple[float, float]
    source: str
    off: float = 0.0


@dataclass(frozen=True)
class Effect:
    """A candidate effect: canonical name, kinds it applies to, its parameters.

    ``change`` and ``presence`` set its :func:`category`; ``seeds`` are its fixed fit starts
    across the range (a kind adds starts informed by the record). An effect whose
    parameters are no fields of the rig's suspension brings its own force term:
    ``velocity_force(values, zdot)`` [N], a function of the velocity only (the fast rig
    tabulates it with the dissipative part of the law, :mod:`.rig_fast`).
    ``degenerates_to`` names the nested effect this one reduces to where its plausibility
    check objects (a Stribeck curve the record never sees fall is a constant friction):
    set aside there, it is no evidence against that effect.
    """

    name: str
    kinds: tuple[str, ...]
    params: tuple[ParamSpec, ...]
    description: str
    change: str = "physics"
    presence: str | None = None
    seeds: tuple[dict[str, float], ...] = ()
    velocity_force: Callable[[dict[str, float], np.ndarray], np.ndarray] | None = None
    degenerates_to: str = ""

    @property
    def names(self) -> tuple[str, ...]:
        """Parameter names of the effect."""
        return tuple(p.name for p in self.params)
