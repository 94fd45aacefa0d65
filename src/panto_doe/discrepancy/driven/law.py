"""The driven kind's force law and the position it drives: the project's suspension law
(:func:`panto_doe.model.forces.suspension_force`) without its top stop and with friction
apart, and the output-error simulation of the mechanism driven by a sampled force (the
elastic part tabulated, :func:`panto_doe.discrepancy.verlet.stormer_verlet`)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from panto_doe.discrepancy import resample
from panto_doe.discrepancy.verlet import NO_TABLE, stormer_verlet
from panto_doe.model.forces import NUMPY_MATH, suspension_force
from panto_doe.model.suspension import end_stop_stiffness


def _law(values: dict[str, float], smoothing: float) -> SimpleNamespace:
    """Parameters as :func:`suspension_force` reads them: no top stop, friction apart."""
    return SimpleNamespace(
        preload_N=values["preload_N"],
        stiffness_N_per_m=values["stiffness_N_per_m"],
        end_stop_distance_m=values["end_stop_distance_m"],
        end_stop_stiffness_N_per_m=end_stop_stiffness(
            values["end_stop_stiffness_N_per_m"], values["stiffness_N_per_m"]
        ),
        end_stop_smoothing_m=smoothing,
        progressive_stiffness_N_per_m3=values["progressive_stiffness_N_per_m3"],
        top_stop_stiffness_N_per_m=0.0,
        viscous_damping_Ns_per_m=values["viscous_damping_Ns_per_m"],
        friction_N=0.0,
        friction_regularisation_velocity_m_per_s=1.0,
        quadratic_damping_Ns2_per_m2=values["quadratic_damping_Ns2_per_m2"],
    )


def smooth_force(values: dict[str, float], x, v, smoothing: float):
    """The law without friction: elastic and viscous/quadratic parts at (x, ẋ)."""
    return suspension_force(NUMPY_MATH, x, v, _law(values, smoothing))


#: Points of the elastic law's table (a uniform x grid three record ranges wide).
N_ELASTIC = 20001


def position_response(
    values: dict[str, float],
    force: np.ndarray,
    dt: float,
    x_init: float,
    v_init: float,
    substeps: int,
    x_span: tuple[float, float],
    v_reg: float,
    smoothing: float,
    interpolation: str = "linear",
) -> np.ndarray:
    """Position driven by the sampled ``force`` from (x_init, v_init), the force between
    samples reconstructed by ``interpolation`` (:func:`panto_doe.discrepancy.resample.
    upsample`)."""
    drive = resample.upsample(force, substeps, interpolation)
    return position_response_fine(
        values, drive, dt, x_init, v_init, substeps, x_span, v_reg, smoothing
    )


def position_response_fine(
    values: dict[str, float],
    drive: np.ndarray,
    dt: float,
    x_init: float,
    v_init: float,
    substeps: int,
    x_span: tuple[float, float],
    v_reg: float,
    smoothing: float,
) -> np.ndarray:
    """Position at every sample driven by ``drive``, the force at every sub-step
    (``(n − 1) · substeps + 1`` values): the elastic part of the project's law tabulated on
    a uniform x grid three record ranges wide, the dissipative part (friction regularised
    F tanh(ẋ/v_reg)) in the compiled integrator."""
    lo, hi = x_span
    width = max(hi - lo, 1e-12)
    xg = np.linspace(lo - width, hi + width, N_ELASTIC)
    zero = np.zeros_like(xg)
    elastic = {**values, "viscous_damping_Ns_per_m": 0.0, "quadratic_damping_Ns2_per_m2": 0.0}
    etab = smooth_force(elastic, xg, zero, smoothing)
    law = [values[name] for name in ("viscous_damping_Ns_per_m", "quadratic_damping_Ns2_per_m2")]
    return stormer_verlet(
        float(x_init),
        float(v_init),
        float(values["mass_kg"]),
        dt / substeps,
        int(substeps),
        np.ascontiguousarray(drive, dtype=float),
        xg[0],
        xg[1] - xg[0],
        etab,
        np.array([*law, values["friction_N"], v_reg], dtype=float),
        NO_TABLE,
    )
