"""Library of candidate effects (canonical names) and their model parameters.

Each effect is a real option of the model: its parameters are fields of the rig's
``suspension`` block (the same names as ``head_suspension.*`` of a parameter set) or, for
line tests, dotted parameter paths of the pantograph model; measurement-chain effects
(:mod:`panto_doe.discrepancy.measurement`) act on the model's output instead. An effect
declares its change (``change``): ``drift`` (a value the base model already has, changed: K,
C, P), ``physics`` (an option the base model may have off: friction 0, no end stop,
hardening 0 — drift when the base has it on, read from ``presence``) or ``measurement``
(the sensor, not the suspension); :func:`category` reads that declaration.

Physical ranges (used by the synthetic tests, never by the fit) come from the paper's Table 2 where
it gives one (C 1–10 Ns/m, K 950–1250 N/m, F 0.1–1 N, S 0.03–0.04 m); the others are
assumptions stated next to them.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from panto_doe.discrepancy.effect_types import DRIFT, MEASUREMENT, Effect, ParamSpec
from panto_doe.discrepancy.stribeck import STRIBECK

__all__ = ["DRIFT", "LIBRARY", "MEASUREMENT", "Effect", "ParamSpec", "category", "effect"]


RIG = ("free_decay", "force_displacement")
LINE = ("line_test",)
_T2 = "Larsson & Drugge Table 2"


def _geom(name: str, low: float, high: float, n: int) -> tuple[dict[str, float], ...]:
    """Fixed starts log-spaced across a range: a decay that sticks has a cost with many
    local minima in the friction force (the rest position jumps with it), so a fit from one
    start finds a minimum near that start; each start costs one simulation."""
    return tuple({name: float(v)} for v in np.geomspace(low, high, n))


_RIG_EFFECTS: tuple[Effect, ...] = (
    Effect(
        "friction",
        RIG,
        (ParamSpec("friction_N", 0.0, 10.0, 0.3, (0.1, 1.0), _T2),),
        "Coulomb friction F sign(ż) (missing or changed)",
        seeds=({"friction_N": 0.3}, *_geom("friction_N", 0.02, 6.0, 12)),
    ),
    Effect(
        "viscous_damping",
        RIG,
        (ParamSpec("viscous_damping_Ns_per_m", 0.0, 60.0, 3.0, (1.0, 10.0), _T2),),
        "changed viscous damping C",
        DRIFT,
        seeds=_geom("viscous_damping_Ns_per_m", 0.3, 50.0, 8),
    ),
    Effect(
        "stiffness",
        RIG,
        (ParamSpec("stiffness_N_per_m", 100.0, 10000.0, 1000.0, (950.0, 1250.0), _T2),),
        "changed spring stiffness K",
        DRIFT,
    ),
    Effect(
        "preload",
        RIG,
        (
            ParamSpec(
                "preload_N",
                0.0,
                100.0,
                10.0,
                (5.0, 20.0),
                "assumed: 5–20 N per suspension, the range the feasibility probe needs for "
                "K's sign in Table 3 (data/model_assumptions.md)",
            ),
        ),
        "changed preload P",
        DRIFT,
    ),
    Effect(
        "end_stop",
        RIG,
        (
            ParamSpec("end_stop_distance_m", 0.002, 0.1, 0.01, (0.03, 0.04), _T2),
            ParamSpec(
                "end_stop_stiffness_N_per_m",
                0.0,
                1e5,
                5000.0,
                (5000.0, 10000.0),
                "assumed: Table 1's 7550 N/m ± a third",
            ),
        ),
        "end stop at S with stiffness K_B (missing or moved)",
        presence="end_stop_stiffness_N_per_m",
    ),
    Effect(
        "progressive_stiffness",
        RIG,
        (
            ParamSpec(
                "progressive_stiffness_N_per_m3",
                0.0,
                5e7,
                1e5,
                (1e5, 5e5),
                "assumed: k3 z³ = 6–30 N at z = 40 mm, i.e. 15–75 % of K z",
            ),
        ),
        "hardening spring k3 z³",
        seeds=_geom("progressive_stiffness_N_per_m3", 1e5, 5e5, 2)
        + _geom("progressive_stiffness_N_per_m3", 1e4, 1e7, 7),
    ),
    Effect(
        "quadratic_damping",
        RIG,
        (
            ParamSpec(
                "quadratic_damping_Ns2_per_m2",
                0.0,
                500.0,
                10.0,
                (5.0, 40.0),
                "assumed: c2 ż|ż| = 0.1–1.6 N at 0.2 m/s, comparable to C ż",
            ),
        ),
        "quadratic (velocity-squared) damping c2 ż|ż|",
        seeds=(
            {"quadratic_damping_Ns2_per_m2": 5.0},
            {"quadratic_damping_Ns2_per_m2": 30.0},
            *_geom("quadratic_damping_Ns2_per_m2", 1.0, 400.0, 7),
        ),
    ),
)

#: line-test effects that change a value the base model has (the others are options)
_LINE_DRIFT = (
    "viscous_damping",
    "stiffness",
    "catenary_mass_damping",
    "contact_wire_mass",
    "contact_wire_tension",
)
_EN50318 = "the EN 50318:2002 reference line (en50318_2002_reference)"
#: line-test name -> (dotted parameter path, fit bounds, scale, physical range, source)
_LINE_SPECS: dict[str, tuple[str, float, float, float, tuple[float, float], str]] = {
    "aero_uplift": (
        "frame.aero_uplift_coefficient_N_per_kmh2",
        0.0,
        0.01,
        0.001,
        (0.0005, 0.0020),
        "assumed: 0.5–2 × Larsson & Drugge Table 1's 0.00105 N/(km/h)²",
    ),
    "head_friction": ("head_suspension.friction_N", 0.0, 10.0, 0.3, (0.1, 1.0), _T2),
    "catenary_damping": (
        "catenary.damping_Ns_per_m",
        0.0,
        200.0,
        5.0,
        (10.0, 40.0),
        "assumed: 2–8 × Larsson & Drugge Table 1's 5 Ns/m",
    ),
    "dropper_stiffness": (
        "catenary.dropper_stiffness_variation",
        0.0,
        1.0,
        0.1,
        (0.05, 0.3),
        "assumed: dropper term α_d 0.05–0.3 (Park, Han & Jang 2003; López-García et al. 2007)",
    ),
    "contact_wire_mass_variation": (
        "catenary.mass_variation",
        0.0,
        1.0,
        0.1,
        (0.1, 0.4),
        "assumed: ±10–40 % periodic contact-wire mass",
    ),
    "viscous_damping": (
        "head_suspension.viscous_damping_Ns_per_m",
        0.0,
        60.0,
        3.0,
        (1.0, 10.0),
        _T2,
    ),
    "stiffness": (
        "head_suspension.stiffness_N_per_m",
        100.0,
        10000.0,
        1000.0,
        (950.0, 1250.0),
        _T2,
    ),
    # the finite-element line's (catenary model fe / fe_modal): a line test offers the
    # effects whose parameters its base model has (line_problem.line_case)
    "catenary_mass_damping": (
        "catenary.rayleigh_mass_coefficient_per_s",
        0.0,
        2.0,
        0.06,
        (0.12, 0.48),
        f"assumed: 2–8 × the Rayleigh mass coefficient of {_EN50318}, as catenary_damping",
    ),
    "contact_wire_mass": (
        "catenary.contact_wire_mass_kg_per_m",
        0.5,
        3.0,
        0.1,
        (0.81, 1.89),
        f"assumed: 0.6–1.4 × the 1.35 kg/m of {_EN50318} (wire sections, wear, clamps, ice)",
    ),
    "contact_wire_tension": (
        "catenary.contact_wire_tension_N",
        5000.0,
        40000.0,
        1000.0,
        (12000.0, 28000.0),
        f"assumed: 0.6–1.4 × the 20 kN of {_EN50318} (tensioning devices, temperature)",
    ),
}


def _line_effects() -> tuple[Effect, ...]:
    return tuple(
        Effect(
            name,
            LINE,
            (ParamSpec(path, lo, hi, sc, phys, src),),
            f"line test: {path}",
            DRIFT if name in _LINE_DRIFT else "physics",
        )
        for name, (path, lo, hi, sc, phys, src) in _LINE_SPECS.items()
    )


LIBRARY: tuple[Effect, ...] = (*_RIG_EFFECTS, STRIBECK, *_line_effects())


def force_terms(values: dict[str, float]) -> list[Callable[[np.ndarray], np.ndarray]]:
    """The own force terms of the library effects whose parameters ``values`` holds."""
    return [
        (lambda v, e=e: e.velocity_force(values, v))
        for e in LIBRARY
        if e.velocity_force is not None and all(p.name in values for p in e.params)
    ]


def effects_for(kind: str) -> tuple[Effect, ...]:
    """The library's candidate effects for one kind of measurement."""
    return tuple(e for e in LIBRARY if kind in e.kinds)


def effect(name: str, kind: str) -> Effect:
    """Look up one effect by canonical name for a kind (KeyError if absent)."""
    for e in effects_for(kind):
        if e.name == name:
            return e
    raise KeyError(name)


#: The category of an effect that changes a value the base model already has.
PARAMETER_DRIFT = "parameter_drift"


def category(effect_: Effect, base: dict[str, float]) -> str:
    """``measurement``, ``parameter_drift`` or ``missing_physics``, as the effect declares.

    A ``physics`` effect is drift when the base model already has the option on: its
    ``presence`` parameter (default its first) is non-zero in ``base``.
    """
    if effect_.change == MEASUREMENT:
        return MEASUREMENT
    if effect_.change == DRIFT:
        return PARAMETER_DRIFT
    key = effect_.presence or effect_.params[0].name
    return PARAMETER_DRIFT if base.get(key, 0.0) != 0.0 else "missing_physics"
