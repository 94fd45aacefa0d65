"""The workflow on rig data from an independent simulator of the issue's rig definition.

The simulator below shares no code with the project: exact Coulomb friction with sticking
(Karnopp: the mass stays at rest while the net elastic force is within ±F), a sharp
end-stop kink, a rigid-looking top stop, symplectic Euler at 10 µs, and for the
force–displacement test a triangular drive with an exactly switching friction sign and a
noise-free displacement. Noise: white 0.2 % of the range plus a bias of 0.3 % (declared
accuracy 0.5 %). The hidden values lie outside the synthetic data's physical ranges
(friction 1.3 N against 0.1–1.0 N), so the fit must find them from its fixed starts.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml

from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.workflow import diagnose

SUSPENSION = {
    "preload_N": 10.0,
    "stiffness_N_per_m": 1000.0,
    "end_stop_distance_m": 0.0335,
    "end_stop_stiffness_N_per_m": 7550.0,
    "viscous_damping_Ns_per_m": 2.6,
    "friction_N": 0.0,
}
RIG = {"mass_kg": 0.8, "static_load_N": 25.0, "initial_compression_m": 0.025}  # the issue's


def _elastic(z: float, p: dict) -> float:
    force = p["preload_N"] + p["stiffness_N_per_m"] * z
    if p["end_stop_stiffness_N_per_m"] > 0 and z > p["end_stop_distance_m"]:
        force += (p["end_stop_stiffness_N_per_m"] - p["stiffness_N_per_m"]) * (
            z - p["end_stop_distance_m"]
        )
    return force + (1e7 * z if z < 0 else 0.0)


def _karnopp_decay(p: dict, t_out: np.ndarray, h: float = 1e-5, rig: dict = RIG) -> np.ndarray:
    m, load = rig["mass_kg"], rig["static_load_N"]
    z, v = rig["initial_compression_m"], 0.0
    out = np.empty(t_out.size)
    friction, damping = p["friction_N"], p["viscous_damping_Ns_per_m"]
    k = 0
    for i in range(round(t_out[-1] / h) + 1):
        while k < t_out.size and t_out[k] <= i * h + 1e-12:
            out[k] = z
            k += 1
        drive = load - _elastic(z, p)
        if v == 0.0 and abs(drive) <= friction:
            continue  # sticking
        direction = np.sign(v) if v != 0.0 else np.sign(drive)
        v_new = v + h * (drive - damping * v - friction * direction) / m
        v = 0.0 if v != 0.0 and np.sign(v_new) != np.sign(v) and friction > 0 else v_new
        z += h * v
    return out


def _diagnose(tmp_path, kind: str, table: dict, rig: dict = RIG):
    """Add the noise, write CSV and experiment file (base model: SUSPENSION), run the search."""
    rng = np.random.default_rng(7)
    column = "displacement_m" if kind == "free_decay" else "force_N"
    y = table[column]
    table[column] = y + rng.normal(0, 0.002 * np.ptp(y), y.size) + 0.003 * np.ptp(y)
    pd.DataFrame(table).to_csv(tmp_path / "m.csv", index=False)
    exp = {
        "kind": kind,
        "data": "m.csv",
        "rig": rig,
        "suspension": SUSPENSION,
        "sensor": {"bias_fraction": 0.005, "drift_fraction": 0.005},
    }
    (tmp_path / "e.yaml").write_text(yaml.safe_dump(exp))
    return diagnose(load_experiment(tmp_path / "e.yaml"))[1]


@pytest.mark.slow
def test_free_decay_with_sticking_friction_from_another_simulator(tmp_path):
    truth = {**SUSPENSION, "friction_N": 1.3}
    t = np.arange(0, 3.0, 2e-3)
    outcome = _diagnose(
        tmp_path, "free_decay", {"time_s": t, "displacement_m": _karnopp_decay(truth, t)}
    )
    assert outcome.verdict == "explained"
    assert outcome.chosen.name == "friction"
    # the noise (0.2 % of a 16 mm range) leaves the friction force resolved to < 1 %
    assert outcome.chosen.result.values["friction_N"] == pytest.approx(1.3, rel=0.01)
    assert outcome.chosen.gap_after < 0.2 * outcome.gap_before


@pytest.mark.parametrize(
    ("hidden", "value", "expected"),
    [
        ("friction_N", 0.8, "friction"),
        ("stiffness_N_per_m", 1150.0, "stiffness"),
        ("preload_N", 14.0, "preload"),
    ],
)
def test_triangle_drive_force_displacement_from_another_simulator(
    tmp_path, hidden, value, expected
):
    truth = {**SUSPENSION, hidden: value}
    t = np.arange(0, 30.0, 0.02)
    z = 0.042 * (1 - np.abs(2 * t / t[-1] - 1))
    v = np.gradient(z, t)
    force = np.array([_elastic(zi, truth) for zi in z])
    force += truth["viscous_damping_Ns_per_m"] * v + truth["friction_N"] * np.sign(v)
    outcome = _diagnose(
        tmp_path, "force_displacement", {"time_s": t, "displacement_m": z, "force_N": force}
    )
    assert outcome.verdict == "explained"
    assert outcome.chosen.name == expected
    assert outcome.chosen.gap_after < 0.2 * outcome.gap_before


@pytest.mark.slow
def test_free_decay_nothing_hidden_from_another_simulator(tmp_path):
    """Negative control: the other simulator's decay of the base model itself."""
    t = np.arange(0, 3.0, 2e-3)
    outcome = _diagnose(
        tmp_path, "free_decay", {"time_s": t, "displacement_m": _karnopp_decay(SUSPENSION, t)}
    )
    assert outcome.verdict == "nothing_missing"


@pytest.mark.slow
def test_free_decay_nothing_hidden_coarse_other_simulator(tmp_path):
    """Negative control with the other simulator's own numerical error: first order at
    50 µs, released at 50 N / 38 mm (the synthetic data's rig). Every parameter absorbs the
    small mismatch about equally (measured: stiffness, preload, quadratic and viscous
    damping within ΔBIC −82 … −75, K 999.90 N/m) and the best closes 30 % of a gap below the
    noise-estimate resolution, so none is named (search._unresolved_gap_objection)."""
    rig = {"mass_kg": 0.8, "static_load_N": 50.0, "initial_compression_m": 0.038}
    t = np.arange(0, 3.0, 2e-3)
    decay = _karnopp_decay(SUSPENSION, t, h=5e-5, rig=rig)
    outcome = _diagnose(tmp_path, "free_decay", {"time_s": t, "displacement_m": decay}, rig)
    assert outcome.verdict == "nothing_missing"
