"""The driven kind on a motor-driven positioning axis with Coulomb friction (inverse dynamics).

Records come from ``positioning_axis.py`` beside this file (closed-form stick–slip under a
sampled PD controller, encoder quantisation; no code of the workflow). The experiment file
is the natural one for such an axis: mass and viscous damping declared off the truth
(90 kg, 150 N s/m against 95.1 kg, 203.5 N s/m), no friction, both refitted, a force bias
within 2 % of the range.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy.integrate import solve_ivp

from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.driven import driven_case
from panto_doe.discrepancy.driven.filtering import inverse_dynamics_width
from panto_doe.discrepancy.driven.spectra import bandwidth_hz, noise_level
from panto_doe.discrepancy.fitting import fit
from panto_doe.discrepancy.workflow import diagnose


def _generator():
    path = Path(__file__).with_name("positioning_axis.py")
    spec = importlib.util.spec_from_file_location("positioning_axis", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


AXIS = _generator()
DECLARED = {
    "mass_kg": 90.0,
    "stiffness_N_per_m": 0.0,
    "viscous_damping_Ns_per_m": 150.0,
    "friction_N": 0.0,
}


def _experiment(tmp: Path, coulomb_N: float, seed: int, n: int) -> Path:
    rec = AXIS.record(AXIS.Axis(coulomb_N=coulomb_N), seed, n=n)
    cols = ("time_s", "force_N", "position_m")
    pd.DataFrame({c: rec[c] for c in cols}).to_csv(tmp / "axis.csv", index=False)
    doc = {
        "kind": "driven",
        "data": "axis.csv",
        "system": DECLARED,
        "refit": ["mass_kg", "viscous_damping_Ns_per_m"],
        "sensor": {"bias_fraction": 0.02, "drift_fraction": 0.0},
    }
    (tmp / "axis.yaml").write_text(yaml.safe_dump(doc), "utf-8")
    return tmp / "axis.yaml"


def _dop853_interval(axis, v0: float, u: float, h: float) -> tuple[float, float]:
    """The same interval by DOP853 (rtol 1e-11), phase by phase: sliding until ẋ = 0, then
    stuck when |u| ≤ F, else sliding on in the direction of u."""
    m, c, f = axis.mass_kg, axis.viscous_Ns_per_m, axis.coulomb_N
    t, x, v = 0.0, 0.0, v0
    while t < h:
        if v == 0.0 and abs(u) <= f:
            return x, 0.0
        s = np.sign(v) if v != 0.0 else np.sign(u)
        stop = lambda _t, y: y[1]  # noqa: E731
        stop.terminal, stop.direction = True, -s
        sol = solve_ivp(
            lambda _t, y, s=s: [y[1], (u - c * y[1] - f * s) / m],
            (t, h),
            [x, v],
            method="DOP853",
            rtol=1e-11,
            atol=1e-14,
            events=stop,
        )
        if sol.status != 1:
            return float(sol.y[0, -1]), float(sol.y[1, -1])
        t, x, v = float(sol.t_events[0][0]), float(sol.y_events[0][0][0]), 0.0
    return x, v


@pytest.mark.parametrize(
    ("u", "v0"),
    [(150.0, 0.05), (-60.0, 0.01), (10.0, 0.002), (10.0, 0.0), (-30.0, 0.0)],
    ids=["slides", "stops-and-reverses", "stops-and-sticks", "stays", "breaks-away"],
)
def test_generator_hold_interval_is_the_exact_stick_slip_motion(u: float, v0: float) -> None:
    """The generator's closed-form interval against DOP853 on m ẍ = u − C ẋ − F sign(ẋ) over
    20 ms: 1e-9 m and 1e-8 m/s (DOP853 at rtol 1e-11 on a motion of ≤ 2 mm)."""
    axis = AXIS.Axis()
    x, v = AXIS._hold_interval(axis, 0.0, v0, u, 0.02)
    x_ref, v_ref = _dop853_interval(axis, v0, u, 0.02)
    assert x == pytest.approx(x_ref, abs=1e-9)
    assert v == pytest.approx(v_ref, abs=1e-8)


def test_inverse_dynamics_filter_passes_the_force_band() -> None:
    """On the axis the force's 99 % band is > 10 × the position's; L's gain is ½ there."""
    rec = AXIS.record(AXIS.Axis(), 1)
    u, x = rec["force_N"], rec["position_m"]
    width, cutoff = inverse_dynamics_width(u, x, 1e-3)
    assert bandwidth_hz(u, 1e-3) > 10 * bandwidth_hz(x, 1e-3)
    assert cutoff == pytest.approx(bandwidth_hz(u, 1e-3), rel=1e-9)
    # exp(−(2π f σ dt)²/2) = ½ at the cut-off
    assert np.exp(-((2 * np.pi * cutoff * width * 1e-3) ** 2) / 2) == pytest.approx(0.5)


def test_noise_level_ignores_a_velocity_correlated_part() -> None:
    """A friction-like force 80 × the noise, 40 tanh(v/0.05), changes the level read above
    the band by less than 10 % (measured +8 %: the steps' harmonics leak above the 99 %
    band), and a wrong level (the record's RMS, 28 × the noise) would fail by far."""
    rng = np.random.default_rng(3)
    t = np.arange(20000) * 1e-3
    v = np.sin(2 * np.pi * 0.4 * t) + 0.5 * np.sin(2 * np.pi * 1.1 * t)
    noise = rng.normal(0.0, 0.5, t.size)
    level, how = noise_level(40.0 * np.tanh(v / 0.05) + noise, 1e-3)
    alone, _ = noise_level(noise, 1e-3)
    assert "above" in how
    assert level == pytest.approx(alone, rel=0.10)
    assert alone == pytest.approx(0.5, rel=0.05)  # ~9000 ordinates: median within ±3 %


def test_linear_step_leaves_zero_friction(tmp_path: Path) -> None:
    """One fit of friction with the refits from F = 0 and the declared (wrong) m, C alone:
    the least-squares step puts F, m and C at the truth (within 3 %: encoder steps, the
    controller's jitter and sticking samples)."""
    case = driven_case(load_experiment(_experiment(tmp_path, 20.4, 4, 6000)))
    friction = next(e for e in case.library if e.name == "friction")
    specs = [*friction.params, *case.refit]
    start = {"friction_N": 0.0, "mass_kg": 90.0, "viscous_damping_Ns_per_m": 150.0}
    res = fit(case.problem, specs, [{**start, "sensor_delay_s": 0.0}], max_nfev=1)
    assert res.values["friction_N"] == pytest.approx(20.4, rel=0.03)
    assert res.values["mass_kg"] == pytest.approx(95.1, rel=0.03)
    assert res.values["viscous_damping_Ns_per_m"] == pytest.approx(203.5, rel=0.03)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 7])
def test_coulomb_friction_named_on_the_positioning_axis(tmp_path: Path, seed: int) -> None:
    """25 000 samples at 1 kHz: friction named with F_c within 10 %, viscous within 15 %,
    mass within 5 % (the targets), and ≥ 60 % of the base model's gap closed."""
    _case, outcome = diagnose(load_experiment(_experiment(tmp_path, 20.4, seed, 25_000)))
    assert outcome.verdict == "explained"
    assert "friction" in {e.name for e in outcome.chosen.effects}
    fitted = outcome.chosen.result.values
    assert fitted["friction_N"] == pytest.approx(20.4, rel=0.10)
    assert fitted["viscous_damping_Ns_per_m"] == pytest.approx(203.5, rel=0.15)
    assert fitted["mass_kg"] == pytest.approx(95.1, rel=0.05)
    assert outcome.chosen.gap_after <= 0.4 * outcome.gap_before


def test_channel_timing_refitted_within_one_sample(tmp_path: Path) -> None:
    """The generator's force is a command held over the interval after its sample, so it
    acts on average half a sample (0.5 ms) after its time stamp: the base fit of a
    frictionless record refits the force channel's timing (driven.library.timing_spec) near −0.5 ms
    (within 0.2 ms: the controller reacts to the encoder's steps, so position noise and
    force are correlated) and the declared bound of one sample, ±1 ms, is not reached."""
    case = driven_case(load_experiment(_experiment(tmp_path, 0.0, 4, 6000)))
    assert [p.name for p in case.refit][-1] == "sensor_delay_s"
    start = {p.name: case.problem.base[p.name] for p in case.refit}
    delay = fit(case.problem, list(case.refit), [start]).values["sensor_delay_s"]
    assert delay == pytest.approx(-5e-4, abs=2e-4)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 7])
def test_positioning_axis_without_friction_nothing_missing(tmp_path: Path, seed: int) -> None:
    _case, outcome = diagnose(load_experiment(_experiment(tmp_path, 0.0, seed, 25_000)))
    assert outcome.verdict == "nothing_missing"
    assert outcome.null.values["mass_kg"] == pytest.approx(95.1, rel=0.05)
