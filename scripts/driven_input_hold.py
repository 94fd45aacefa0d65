"""How much of output_error's misfit on a coarse record is the force between samples.

The generator's force is a smooth multisine; the workflow's integrator
(:func:`panto_doe.discrepancy.driven.law.position_response`) sees it only at the samples
and reconstructs it in between (:mod:`panto_doe.discrepancy.resample`). With the true
parameters of the score table's base system (m 2 kg, K 2000 N/m, C 20 Ns/m; control seed 6000 of
scripts/driven_scores.py), this prints the RMS of model minus exact response over the
position noise of the score table (0.05 % of the range), with the sampled force held linear,
reconstructed band-limited, with the exact force at every sub-step, and — the floor no
model removes — band-limited from samples carrying the score table's force noise (0.3 % of
the range per sample, white): at a tenth of the rate the same noise per sample has ten
times the spectral density in the band the mechanism responds to, and its response is
peaked at the resonance.

    python scripts/driven_input_hold.py
"""

from __future__ import annotations

import numpy as np
from generators.driven_generator import TrueSystem, multisine, simulate_exact

from panto_doe.discrepancy.driven.law import position_response, position_response_fine

SYSTEM = {
    "mass_kg": 2.0,
    "stiffness_N_per_m": 2000.0,
    "viscous_damping_Ns_per_m": 20.0,
    "friction_N": 0.0,
    "preload_N": 0.0,
    "end_stop_distance_m": 0.0,
    "end_stop_stiffness_N_per_m": 0.0,
    "progressive_stiffness_N_per_m3": 0.0,
    "quadratic_damping_Ns2_per_m2": 0.0,
}
SUBSTEPS = 16  # ω h = 31.6 rad/s · 1.25 ms = 0.04 at 50 Hz: integration error negligible
POSITION_NOISE = 0.0005  # of the range, as scripts/driven_scores.py
FORCE_NOISE = 0.003  # of the range, per sample, as scripts/driven_scores.py
HOLDS = ("linear", "bandlimited", "exact", "noisy")
LABELS = {
    "linear": "sampled force, linear",
    "bandlimited": "sampled force, band-limited",
    "exact": "exact force",
    "noisy": "band-limited, with the force noise",
}


def misfit(fs_hz: float) -> dict[str, float]:
    """RMS(model − exact response) / position noise, per way of giving the force."""
    u = multisine(np.random.default_rng(6000), 0.5, 15.0, 50.0)
    t = np.arange(round(20.0 * fs_hz)) / fs_hz
    x, _ = simulate_exact(TrueSystem(2.0, 2000.0, 20.0), u, t)
    span, dt = (float(x.min()), float(x.max())), 1.0 / fs_hz
    fine_t = np.arange((t.size - 1) * SUBSTEPS + 1) * dt / SUBSTEPS
    noise = POSITION_NOISE * np.ptp(x)
    out = {}
    for hold in HOLDS:
        if hold == "exact":
            y = position_response_fine(SYSTEM, u(fine_t), dt, x[0], 0.0, SUBSTEPS, span, 1e-3, 2e-4)
        else:
            force = u(t)
            if hold == "noisy":
                spread = FORCE_NOISE * np.ptp(force)
                force = force + np.random.default_rng(1).normal(0.0, spread, force.size)
            how = "linear" if hold == "linear" else "bandlimited"
            y = position_response(SYSTEM, force, dt, x[0], 0.0, SUBSTEPS, span, 1e-3, 2e-4, how)
        out[hold] = float(np.sqrt(np.mean((y - x) ** 2)) / noise)
    return out


if __name__ == "__main__":
    for fs in (500.0, 50.0):
        rms = misfit(fs)
        print(
            f"{fs:g} Hz: model - exact response = "
            + ", ".join(f"{rms[h]:.2f} x noise ({LABELS[h]})" for h in HOLDS)
        )
