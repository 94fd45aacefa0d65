"""Measurement-chain effects: the sensor between the mechanism and the record.

A record is the mechanism's output seen through its sensor. Four candidates, category
``measurement``, act on the model's output of each channel instead of on its force law, so
every kind (rig, driven, line test) has them, and a fifth where a record's force sensor
carries a mass the model's acceleration shows (line tests):

- ``sensor_delay``: a pure delay d (``y(t) = ŷ(t − d)``, linear interpolation). It may be
  negative: the compared channel then leads — the *other* sensor of the record (the
  imposed displacement, the driving force) lags, or the record's time origin is late.
- ``sensor_lowpass``: a first-order low-pass ``1 / (1 + τ s)``, corner ``1 / (2π τ)``.
- ``sensor_lowpass2``: a second-order low-pass ``ω² / (s² + 2ζ ω s + ω²)``, ω = 1/τ,
  corner (natural frequency) ``1 / (2π τ)``, with its damping ratio ζ fitted: a sensor's
  second-order chain is not always a Butterworth filter (ζ = 1/√2) — a Bessel design has
  ζ = √3/2, a critically damped one 1, an oil-damped seismic pick-up about 0.6–0.7, a
  Chebyshev design with 1 dB ripple about 0.52. Physical range 0.5–1.0 (that span); fit
  bounds 0.2–2.0, wider, so that the fit is not pinned at the physical range's edge (a
  value outside it is reported, not clipped). Starts: 0.5, 1/√2 and 1 at each time
  constant's start. Without the parameter the filter is a Butterworth one.
- ``sensor_gain``: a calibration (gain) error g, ``y = g ŷ``.
- ``sensor_inertia``: the load cells' own mass error m (``y = ŷ + m a``), for the contact
  force of a line test. The contact force of a line test is measured by load cells under
  each collector strip plus accelerometers on it (EN 50317 practice): the strip's mass m_s
  above the cells needs force to accelerate, so by Newton's law for that mass the cells read
  ``F_cells = F_contact + m_s a`` (a the strip's vertical acceleration, z up — the same as
  ``F_contact − m a`` with a taken downward), and the record is corrected by subtracting
  ``m_corr a``. A record left uncorrected, or corrected with a wrong mass, therefore differs
  from the contact force by ``m a``, m = m_s − m_corr: positive when under-corrected (m_s
  when not corrected at all), negative when over-corrected. ``a`` is the model's own,
  noise-free acceleration of the strip's centre of mass (the solver's, not a difference
  quotient: ``panto_doe.model.pantograph.wbl88.strip_acceleration_column``), which carries the
  whole mass whatever the contact point along the strip. Physical range ±m_s of the
  parameter set in use (``head.strip_mass_kg``; from no correction to one of twice the
  mass): the cells sit under the strip, so no more than its mass is above them. Fit bounds
  ±3 m_s, wider, so that the fit is not pinned at the physical range's edge (a value
  outside it is reported, not clipped); starts ±m_s/4 and ±3m_s/4 (the record is linear in
  m, so any start converges). Offered only where the problem states the sensed mass and
  its acceleration (:attr:`~panto_doe.discrepancy.fitting.Problem.sensed_mass_kg`): not
  for a rig's force–displacement test, whose quasi-static motion (accelerations of mm/s²)
  gives a mass error far below the force noise, nor for a driven record, whose refitted
  moving mass already absorbs it.

The low-pass filters model the compared channel's own sensor: the displacement of a free
decay, the force of a force–displacement test or of inverse dynamics, the position of an
output-error fit, the contact force of a line test. Filters start in steady state at the
record's first model value and are discretised exactly for an input linear between samples
(first-order hold). Bounds and starts scale with the record's dominant period T: delays
within ±T/2, time constants up to 2T (corners down to 1/(4πT)).
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.signal import cont2discrete, lfilter, lfilter_zi

from panto_doe.discrepancy.effects import MEASUREMENT, Effect, ParamSpec

DELAY = "sensor_delay_s"
LOWPASS = "sensor_lowpass_time_constant_s"
LOWPASS2 = "sensor_lowpass2_time_constant_s"
LOWPASS2_DAMPING = "sensor_lowpass2_damping_ratio"
#: ζ of the second-order low-pass where it is not fitted (Butterworth: maximally flat).
BUTTERWORTH_DAMPING_RATIO = 1.0 / np.sqrt(2.0)
GAIN = "sensor_gain"
INERTIA = "sensor_inertia_mass_kg"
#: Parameter names of the measurement chain (never passed to a kind's simulator).
NAMES = (DELAY, LOWPASS, LOWPASS2, LOWPASS2_DAMPING, GAIN, INERTIA)
_SOURCE = "assumed: bounds from the record's dominant period T"
_DAMPING_SOURCE = (
    "second-order filter designs: Chebyshev 1 dB ripple ζ ≈ 0.52, Butterworth 1/√2, "
    "Bessel √3/2, critical damping 1 (module docstring)"
)


def inertia_effect(kinds: tuple[str, ...], sensed_mass_kg: float) -> Effect:
    """``sensor_inertia`` for a force sensor under a mass of ``sensed_mass_kg`` (the
    module docstring: physical range ±that mass, fit bounds ±3 times it)."""
    m = float(sensed_mass_kg)
    source = (
        f"load cells under the collector strip: at most its mass ({m:g} kg, parameter set's "
        "head.strip_mass_kg) above them, uncorrected (+) to corrected twice (−)"
    )
    return Effect(
        "sensor_inertia",
        kinds,
        (ParamSpec(INERTIA, -3.0 * m, 3.0 * m, 0.25 * m, (-m, m), source),),
        "inertia of the mass above the force sensor, not (or wrongly) corrected",
        MEASUREMENT,
        seeds=tuple({INERTIA: f * m} for f in (0.25, -0.25, 0.75, -0.75)),
    )


def measurement_effects(
    kinds: tuple[str, ...], period_s: float, sensed_mass_kg: float | None = None
) -> tuple[Effect, ...]:
    """The sensor effects for a record of dominant period ``period_s``: four for every
    record, and ``sensor_inertia`` when the force sensor carries ``sensed_mass_kg``."""
    p = max(float(period_s), 1e-9)
    lag = (0.02, 0.05, 0.1, 0.2, 0.4, 0.8)

    def effect(name, specs, seeds, description):
        return Effect(name, kinds, specs, description, MEASUREMENT, seeds=seeds)

    return (
        effect(
            "sensor_delay",
            (ParamSpec(DELAY, -0.5 * p, 0.5 * p, 0.02 * p, (-0.5 * p, 0.5 * p), _SOURCE),),
            tuple({DELAY: s * f * p} for f in (0.01, 0.03, 0.1, 0.25) for s in (1.0, -1.0)),
            "pure delay of the measured channel",
        ),
        effect(
            "sensor_lowpass",
            (ParamSpec(LOWPASS, 0.0, 2.0 * p, 0.05 * p, (0.0, 2.0 * p), _SOURCE),),
            tuple({LOWPASS: f * p} for f in lag),
            "first-order low-pass of the sensor (fitted corner)",
        ),
        effect(
            "sensor_lowpass2",
            (
                ParamSpec(LOWPASS2, 0.0, 2.0 * p, 0.05 * p, (0.0, 2.0 * p), _SOURCE),
                ParamSpec(
                    LOWPASS2_DAMPING,
                    0.2,
                    2.0,
                    BUTTERWORTH_DAMPING_RATIO,
                    (0.5, 1.0),
                    _DAMPING_SOURCE,
                    BUTTERWORTH_DAMPING_RATIO,
                ),
            ),
            tuple(
                {LOWPASS2: f * p, LOWPASS2_DAMPING: z}
                for f in lag
                for z in (0.5, BUTTERWORTH_DAMPING_RATIO, 1.0)
            ),
            "second-order low-pass of the sensor (fitted corner and damping ratio)",
        ),
        effect(
            "sensor_gain",
            (
                ParamSpec(
                    GAIN, 0.5, 2.0, 0.1, (0.9, 1.1), "assumed: a calibration within ×/÷ 2", 1.0
                ),
            ),
            tuple({GAIN: g} for g in (0.8, 0.95, 1.05, 1.25)),
            "gain (calibration) error of the sensor",
        ),
        *(() if sensed_mass_kg is None else (inertia_effect(kinds, sensed_mass_kg),)),
    )


def corner_hz(time_constant_s: float) -> float:
    """Corner frequency 1/(2π τ) of a low-pass of time constant τ [Hz] (inf for τ = 0)."""
    return float(np.inf) if time_constant_s <= 0 else 1.0 / (2.0 * np.pi * time_constant_s)


#: A low-pass whose time constant is below 1/IDENTITY_STEP of the sample step is the identity:
#: it moves its output by ~1e-7 of the signal's amplitude (a sine of 200 samples a period),
#: far below any record's noise, and the fit's lower bound τ = 0 would otherwise reach
#: steps dt/τ whose matrix exponential overflows.
IDENTITY_STEP = 1e6


def _lowpass(y: np.ndarray, step: float, den: list[float]) -> np.ndarray:
    """``y`` through the unit-DC-gain low-pass ``1 / den(s)`` (steady state at ``y[0]``).

    Time is in units of the filter's time constant τ (``step`` = dt/τ, ``den`` in s τ): the
    discrete filter is the same, but a τ far below dt no longer puts 1/τ² into the state
    matrix (which overflowed cont2discrete's matrix exponential).
    """
    b, a, zi = _discrete_lowpass(float(step), tuple(den))
    return lfilter(b, a, y, zi=zi * y[0])[0]


@functools.lru_cache(maxsize=64)
def _discrete_lowpass(step: float, den: tuple[float, ...]):
    """(b, a, unit initial state) of :func:`_lowpass`'s discrete filter, kept for the last
    steps: a fit applies one chain to several signals (the inverse-dynamics regressors)."""
    b, a, _ = cont2discrete(([1.0], list(den)), step, method="foh")
    b = np.atleast_1d(np.squeeze(b))
    return b, a, lfilter_zi(b, a)


def apply_chain(
    values: dict[str, float],
    t: np.ndarray,
    y: np.ndarray,
    channel: np.ndarray,
    acceleration: np.ndarray | None = None,
) -> np.ndarray:
    """The model output ``y`` as the sensor records it (parameters absent: unchanged).

    ``acceleration`` is the model's acceleration of the sensed mass at every sample (needed
    by ``sensor_inertia``, which acts first: the mass loads the sensing element, whose
    signal the filters, the delay and the gain then act on).
    """
    mass = values.get(INERTIA, 0.0)
    if mass != 0.0:
        if acceleration is None:
            raise ValueError(f"{INERTIA} needs the model's acceleration of the sensed mass")
        y = y + mass * acceleration
    delay = values.get(DELAY, 0.0)
    zeta = values.get(LOWPASS2_DAMPING, BUTTERWORTH_DAMPING_RATIO)
    filters = [
        (tau, den)
        for tau, den in (
            (values.get(LOWPASS, 0.0), [1.0, 1.0]),
            (values.get(LOWPASS2, 0.0), [1.0, 2.0 * zeta, 1.0]),
        )
        if tau > 0.0
    ]
    if delay == 0.0 and not filters and GAIN not in values:
        return y
    out = np.array(y, float)
    one = channel.size == 0 or bool(np.all(channel == channel[0]))  # one channel: no sort
    for c in channel[:1] if one else np.unique(channel):
        idx = slice(None) if one else np.flatnonzero(channel == c)
        tc, seg = t[idx], out[idx]
        dt = float(np.median(np.diff(tc)))
        for tau, den in filters:
            if dt / tau < IDENTITY_STEP:
                seg = _lowpass(seg, dt / tau, den)
        if delay != 0.0:
            seg = np.interp(tc - delay, tc, seg)
        out[idx] = values.get(GAIN, 1.0) * seg
    return out


def split(values: dict[str, float]) -> tuple[dict[str, float], dict[str, float]]:
    """(the kind's own parameters, the measurement chain's) of a parameter dict."""
    own = {k: v for k, v in values.items() if k not in NAMES}
    return own, {k: v for k, v in values.items() if k in NAMES}
