"""The driven kind's candidate effects and the nuisances every model refits: bounds and
scales from the record's ranges."""

from __future__ import annotations

import dataclasses

from panto_doe.discrepancy import measurement
from panto_doe.discrepancy.driven.schema import NAME, DrivenExperiment
from panto_doe.discrepancy.effects import Effect, ParamSpec, effect

#: A record's ranges for a library built only for its names and descriptions (its bounds
#: scale with the record; the names do not).
UNIT_SCALES = {"force": 1.0, "position": 1.0, "velocity": 1.0, "x_min": -1.0, "x_max": 1.0}
#: Output error: the fitted initial state (position, velocity) of the record.
INITIAL_STATE = ("initial_position_m", "initial_velocity_m_per_s")


def driven_effects(scales: dict[str, float]) -> tuple[Effect, ...]:
    """The library's effects for this record, bounds and scales from the record's ranges.

    ``scales``: ``force`` R_u, ``position`` R_x, ``velocity`` R_v, ``x_min``, ``x_max``.
    A progressive (cubic) term may soften as well as harden here (k3 of either sign): a
    drive's travel is two-sided. The end stop's S may lie anywhere in the travel; a stop
    the record does not pass on both sides is set aside before it is named
    (:mod:`panto_doe.discrepancy.plausibility`: this rule replaces a bound of 10–90 % of the
    samples chosen after seeing table cases).
    """
    ru, rx, rv = scales["force"], scales["position"], scales["velocity"]
    src = "assumed: bounds from the record's ranges (force, position, velocity)"

    def spec(name, lo, hi, sc):
        return ParamSpec(name, lo, hi, sc, (lo, hi), src)

    k_sc = ru / rx
    table = (
        ("friction", (spec("friction_N", 0.0, ru, 0.02 * ru),), "Coulomb friction F sign(ẋ)"),
        (
            "viscous_damping",
            (spec("viscous_damping_Ns_per_m", 0.0, 1e3 * ru / rv, ru / rv),),
            "changed viscous damping C",
        ),
        (
            "stiffness",
            (spec("stiffness_N_per_m", 0.0, 1e3 * k_sc, k_sc),),
            "changed (or missing) spring stiffness K",
        ),
        ("preload", (spec("preload_N", -ru, ru, 0.02 * ru),), "constant force P"),
        (
            "end_stop",
            (
                spec(
                    "end_stop_distance_m",
                    scales["x_min"],
                    scales["x_max"],
                    0.1 * rx,
                ),
                spec("end_stop_stiffness_N_per_m", 0.0, 1e4 * k_sc, 10 * k_sc),
            ),
            "end stop at S (x > S) with stiffness K_B",
        ),
        (
            "progressive_stiffness",
            (
                spec(
                    "progressive_stiffness_N_per_m3",
                    -1e4 * ru / rx**3,
                    1e4 * ru / rx**3,
                    ru / rx**3,
                ),
            ),
            "cubic spring k3 x³ (hardening > 0, softening < 0)",
        ),
        (
            "quadratic_damping",
            (spec("quadratic_damping_Ns2_per_m2", 0.0, 1e3 * ru / rv**2, ru / rv**2),),
            "quadratic damping c2 ẋ|ẋ|",
        ),
    )
    return tuple(
        dataclasses.replace(
            effect(name, "free_decay"), kinds=(NAME,), params=params, description=desc, seeds=()
        )
        for name, params, desc in table
    )


def _mass_spec(scales: dict[str, float]) -> ParamSpec:
    m_sc = scales["force"] / max(scales["acceleration"], 1e-300)
    return ParamSpec("mass_kg", 1e-6 * m_sc, 1e4 * m_sc, m_sc, (0.0, 1e4 * m_sc), "refit")


def refit_specs(exp: DrivenExperiment, effects, scales) -> tuple[ParamSpec, ...]:
    """Specs of the declared refits (the effects' own, the mass from the record's scales)."""
    specs = {p.name: p for e in effects for p in e.params}
    specs["mass_kg"] = _mass_spec(scales)
    return tuple(specs[name] for name in exp.refit)


def bias_spec(declared_N: float, bound_N: float) -> ParamSpec:
    """The force sensor's bias of an inverse-dynamics record as the constant force P within
    the declared accuracy ``bound_N`` of the declared P: refitted with the base values.

    In inverse dynamics a force-sensor bias and a constant force are the same term, except
    where the mechanism may stick: friction there is the measured force less the rest of
    the law (set-valued), which takes the bias along as P, not as a bias added to the
    prediction afterwards (the sticking samples then kept the bias and the sliding ones did
    not, and a ``preload`` of the bias's size was named beside friction). The ``preload``
    candidate is P beyond the sensor's accuracy.
    """
    return ParamSpec(
        "preload_N",
        declared_N - bound_N,
        declared_N + bound_N,
        max(0.1 * bound_N, 1e-12),
        (declared_N - bound_N, declared_N + bound_N),
        "the force sensor's declared bias (of the force record's range)",
    )


def timing_spec(dt: float) -> ParamSpec:
    """The force channel's timing against the position's, within one sampling interval
    ``dt``: a nuisance every inverse-dynamics model refits (as the sensor's bias), not an
    effect.

    A sampled record aligns its channels only to within one interval: a force that is a
    digital drive's command acts over the interval after its sample (zero-order hold: on
    average dt/2 later than its time stamp), a multiplexed acquisition reads its channels up
    to dt apart, and a sample may stand for an instant or for its interval's mean. Inverse
    dynamics compares the force with the position's second derivative sample by sample, so
    such a skew leaves a residual proportional to the force's rate that a long, quiet record
    resolves: half a millisecond at 1 kHz was ΔBIC −314 on a frictionless axis, named as a
    ``sensor_delay`` although nothing was missing (``tests/discrepancy/
    test_positioning_axis.py``). Delays beyond one interval remain the ``sensor_delay``
    candidate's.
    """
    return ParamSpec(
        measurement.DELAY,
        -dt,
        dt,
        0.1 * dt,
        (-dt, dt),
        "the record's sampling: channels aligned to within one sampling interval",
    )


def sensor_specs(exp: DrivenExperiment, scales) -> tuple[ParamSpec, ...]:
    """Output error: the force sensor's bias and drift as bounded input parameters."""
    out = []
    for name, frac in (
        ("force_bias_N", exp.sensor.bias_fraction),
        ("force_drift_N", exp.sensor.drift_fraction),
    ):
        if frac > 0:
            b = frac * scales["force"]
            out.append(ParamSpec(name, -b, b, max(b, 1e-12), (-b, b), "declared sensor accuracy"))
    return tuple(out)


def initial_state_specs(base: dict[str, float], scales) -> tuple[ParamSpec, ...]:
    """Output error: the initial position and velocity, fitted in every model around their
    filtered estimates (the first sample of L x and L ẋ, :class:`InverseDynamics`).

    On a coarse record the filtered velocity at the record's first sample is poor: on four
    records of the score table at 50 Hz (6 samples a period) it was off by 0.01–0.11 m/s of
    a ≈ 3 m/s range, a free oscillation at the resonance of up to 18 × the position noise in
    the first seconds, which a candidate was then judged on (a spectral peak at the dominant
    frequency). Bounds: the estimates ± a tenth of the position range and ± the velocity
    range, wide beside those errors.
    """
    half = {INITIAL_STATE[0]: 0.1 * scales["position"], INITIAL_STATE[1]: scales["velocity"]}
    return tuple(
        ParamSpec(
            name,
            base[name] - h,
            base[name] + h,
            0.01 * h,
            (base[name] - h, base[name] + h),
            "the record's first sample (filtered)",
            off=base[name],
        )
        for name, h in half.items()
    )
