"""Experiment kind ``driven``: a one-DOF mechanism driven by a measured force.

Model: ``m ẍ + f(x, ẋ) = u(t)`` with u (the force, measured) and x (the position,
measured), f the project's suspension law
(:func:`panto_doe.model.forces.suspension_force`, the one law written once; its top stop is
switched off — a drive has no stop at x = 0) plus the candidate effects of the library::

    f = P + K x + (K_B − K) ramp(x − S) + k3 x³ + C ẋ + c2 ẋ|ẋ| + F sign(ẋ)

Experiment file (names fixed so that other tools can write it)::

    kind: driven
    method: inverse_dynamics        # default; or output_error
    data: ../measurements/drive.csv # columns time_s, force_N, position_m
    rows: [0, 40000]                # optional: 0-based data rows [first, last) of the record
    columns: {force_N: input_V, position_m: output_V}   # optional: CSV names
    units: {force_N: V, position_m: V}                   # optional: units of the columns
    system: {mass_kg: 90.0, stiffness_N_per_m: 0.0, viscous_damping_Ns_per_m: 150.0,
             friction_N: 0.0}       # the base model (0 = absent)
    refit: [mass_kg, viscous_damping_Ns_per_m]   # refitted in the base model and every candidate
    sensor: {bias_fraction: 0.02, drift_fraction: 0.0}  # of the force record's range
    tolerance: {viscous_damping_Ns_per_m: 0.1}  # optional: accuracy of base values (fraction)
    validate: ../measurements/other.csv     # optional; or {data: ..., rows: [a, b]}
    substeps: 8                     # optional, output_error: integration steps per sample
    input_interpolation: bandlimited  # optional, output_error: the force between samples

Units: force columns in N, kN, V or mV; position in m, mm, um, V or mV (converted to the
first of each family). When a column is not in N or m (an electronic analogue in volts),
the parameter names keep their canonical spelling and mean *per unit of the record*:
``mass_kg`` is then [force unit · s² / position unit], ``stiffness_N_per_m`` [force unit /
position unit], ``friction_N`` [force unit] and so on — ``discrepancy.json`` lists the unit
of every parameter under ``parameter_units``.

Methods
-------
``inverse_dynamics`` (default): the force the model needs to move as measured against the
measured force, both filtered by one zero-phase Gaussian filter L
(:class:`.filtering.InverseDynamics`): ``L u`` against ``m L(ẍ) + P + K L(x) + C L(ẋ) +
L(non-linear terms)``, where L(ẋ) and L(ẍ) are the exact derivatives of the filtered
position (the Gaussian's derivative kernels), so the comparison is exact for a linear model
whatever the width. The width puts L's gain at one half at the wider of the force's and the
motion's 99 % bandwidths (:func:`.filtering.inverse_dynamics_width`: a zero-phase low-pass of the
position before exact differentiation, and the same low-pass of the force, as parallel
filtering in identification practice; the cut-off is stated in the notes); the ends (8
widths) are trimmed. The white-noise levels of force and position are read from their
spectra above their bands (:func:`.spectra.noise_level`), where no systematic, velocity-correlated
residual reaches. The parameters linear in the law (mass, K, C, P, k3, c2, and F through
the sign of the velocity) are solved by a least-squares step from every start of every fit
(:func:`.problem.linear_step`), jointly with the refitted base values and the sensor bias, so no
base refit absorbs an effect before the effect is fitted. Coulomb friction is
set-valued: where the velocity is within its noise of zero the mechanism may stick, and the
model's friction force is the value in [−F, F] nearest the measured force. Robust when
there is no restoring spring (a drive); it needs several samples per period of the motion
(the report says when the record is too coarse, :func:`.spectra.samples_per_period`).

``output_error``: the position the model computes when driven by the measured force,
against the measured position, from an initial state fitted in every model
(:func:`.library.initial_state_specs`). The force between samples
(:mod:`panto_doe.discrepancy.resample`): ``input_interpolation`` as declared, else
band-limited (Whittaker–Shannon, a windowed sinc) when the record is coarse — fewer than
:data:`.problem.MIN_SAMPLES_PER_PERIOD` samples per period of the force's 99 % bandwidth, where a
linear hold's gain error at the band edge exceeds 0.8 % (at 3 samples a period it is 26 %
and leaves several times the position noise at the true parameters,
``scripts/driven_input_hold.py``) — and linear otherwise (no assumption about the
acquisition, no ringing next to steps). The band-limited one assumes the record's force
was band-limited below the Nyquist frequency (an anti-aliased acquisition); a drive switched
by a digital controller and recorded without anti-aliasing is not, and wants ``linear``.
Störmer–Verlet, the dissipative force (damping, friction, quadratic damping) by the
trapezoidal rule, its implicit half linearly implicit (second order), ``substeps`` steps
per sample
(default: ω h ≤ :data:`.problem.OMEGA_STEP`, ω the fastest natural frequency of the base law). A
force-sensor bias and drift, bounded as declared, are input parameters of every model.
Needs a restoring force (or the position wanders with any force error).
"""

from __future__ import annotations

import numpy as np

from panto_doe.discrepancy import measurement
from panto_doe.discrepancy.case import Case
from panto_doe.discrepancy.driven.corrected import DrivenOutputs
from panto_doe.discrepancy.driven.library import (
    UNIT_SCALES,
    bias_spec,
    driven_effects,
    initial_state_specs,
    refit_specs,
    sensor_specs,
    timing_spec,
)
from panto_doe.discrepancy.driven.problem import driven_problem
from panto_doe.discrepancy.driven.schema import NAME, DrivenExperiment, load_driven
from panto_doe.discrepancy.driven.spectra import samples_per_period
from panto_doe.discrepancy.driven.starts import driven_seeds, null_start
from panto_doe.discrepancy.kind import ExperimentKind
from panto_doe.discrepancy.plausibility import mechanism_checks


def driven_case(exp: DrivenExperiment):
    """The workflow's case of a driven experiment (problem, library, seeds, refits, outputs).

    The refitted base values start from the better of the declared values and their
    equation-error estimate (:func:`null_start`); every candidate refits them too.
    """
    problem, setup = driven_problem(exp)
    effects = driven_effects(setup.scales)
    refit = refit_specs(exp, effects, setup.scales)
    if setup.method == "inverse_dynamics":
        force = exp.runs[0].table["force_N"].to_numpy()
        bias = exp.sensor.bias_fraction * float(np.ptp(force))
        refit = (*refit, bias_spec(problem.base["preload_N"], bias), timing_spec(setup.inverse.dt))
        problem.base[measurement.DELAY] = 0.0
    if setup.method == "output_error":
        refit = (
            refit
            + sensor_specs(exp, setup.scales)
            + initial_state_specs(problem.base, setup.scales)
        )
    problem.base.update(null_start(setup.inverse, problem, refit))
    seeds = driven_seeds(setup.inverse, problem, setup.scales, refit)
    fingerprint = {
        "method": setup.method,
        "filter_width_samples": setup.window,
        "substeps": setup.substeps,
        "input_interpolation": setup.interpolation if setup.method == "output_error" else None,
        "samples_per_period": samples_per_period(
            exp.runs[0].table["position_m"].to_numpy(), float(np.median(np.diff(problem.t)))
        ),
    }
    return Case(
        problem,
        effects,
        seeds,
        refit,
        fingerprint,
        {name: name for name in problem.base},
        # pairs by forward selection (the best single with every other effect, and the
        # pairs among the best singles), as on line tests: output error's evaluations are
        # simulations; inverse dynamics refits every single's linear parameters jointly
        # with the base values (linear_step), so a single is not left biased by a missing
        # partner
        all_pairs=False,
        outputs=DrivenOutputs(exp, setup),
        plausible=mechanism_checks(
            exp.runs[0].table["time_s"].to_numpy(),
            exp.runs[0].table["position_m"].to_numpy(),
            problem.base,
        ),
        tolerance=exp.tolerance,
    )


KIND = ExperimentKind(
    name=NAME,
    load=load_driven,
    build_case=driven_case,
    candidates=lambda: driven_effects(UNIT_SCALES),
)
