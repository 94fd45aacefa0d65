"""Experiment kind ``driven``: differentiator, methods, generator, verdicts, input."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from generators.driven_generator import (
    TrueSystem,
    generate,
    multisine,
    simulate_exact,
)

from panto_doe.cli import EXIT_BAD_INPUT, main
from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.driven.filtering import InverseDynamics, gaussian
from panto_doe.discrepancy.driven.law import position_response
from panto_doe.discrepancy.driven.problem import input_interpolation
from panto_doe.discrepancy.workflow import diagnose, run_discrepancy
from panto_doe.errors import InputError

SPRING = {
    "mass_kg": 2.0,
    "stiffness_N_per_m": 2000.0,
    "viscous_damping_Ns_per_m": 20.0,
    "friction_N": 0.0,
}
ZERO = {
    "preload_N": 0.0,
    "end_stop_distance_m": 0.0,
    "end_stop_stiffness_N_per_m": 0.0,
    "progressive_stiffness_N_per_m3": 0.0,
    "quadratic_damping_Ns2_per_m2": 0.0,
}


def _write(tmp: Path, rec, doc: dict, scale_x: float = 1.0) -> Path:
    pd.DataFrame({"time_s": rec.t, "force_N": rec.u, "position_m": rec.x * scale_x}).to_csv(
        tmp / "drive.csv", index=False
    )
    path = tmp / "drive.yaml"
    path.write_text(yaml.safe_dump({"kind": "driven", "data": "drive.csv", **doc}), "utf-8")
    return path


def _record(system: dict, seed: int, duration: float = 8.0, f_hi: float = 15.0, **noise):
    rng = np.random.default_rng(seed)
    u = multisine(rng, 0.5, f_hi, 50.0)
    return generate(
        TrueSystem(**system),
        u,
        duration,
        500.0,
        rng,
        noise.get("force", 0.003),
        noise.get("position", 0.0005),
        noise.get("bias", 0.01),
        noise.get("drift", 0.005),
    )


@pytest.mark.parametrize("width", [1.5, 3.0, 12.0])
def test_gaussian_differentiator_is_exact_on_band_limited_signals(width: float) -> None:
    """L(x), L(ẋ), L(ẍ) of a sampled sine are gain·(x, ẋ, ẍ) to 1e-9 (interior)."""
    dt = 0.002
    t = np.arange(4000) * dt
    for f in (0.7, 5.0, 40.0):
        w = 2 * np.pi * f
        gain = np.exp(-((w * width * dt) ** 2) / 2)
        inner = slice(200, -200)
        for k in range(3):
            exact = gain * np.imag(np.exp(1j * w * t) * (1j * w) ** k)
            err = np.abs(gaussian(np.sin(w * t), width, dt, k) - exact)[inner].max()
            assert err <= 1e-9 * w**k


def test_inverse_dynamics_is_exact_for_a_linear_model() -> None:
    """Noise-free record of the independent generator: residual < 1e-9 of the force range."""
    rec = _record(SPRING, 1, duration=4.0, force=0, position=0, bias=0, drift=0)
    for width in (2.0, 10.0):
        inv = InverseDynamics(rec.t, rec.u, rec.x, 0.002, width=width)
        r = inv.y - inv.predict({**SPRING, **ZERO})
        assert np.abs(r).max() < 1e-9 * np.ptp(rec.u)


def test_generator_sticks_exactly() -> None:
    """A force below the friction limit never moves the mass; above it, it does."""
    rng = np.random.default_rng(0)
    u = multisine(rng, 0.5, 2.0, 1.0)
    t = np.arange(1000) * 0.002
    sys_ = TrueSystem(1.0, 0.0, 5.0, friction_N=10.0)
    rec = generate(sys_, u, 2.0, 500.0, rng, 0, 0)
    assert np.ptp(rec.x_true) == 0.0 and rec.info["stuck_share"] > 0.999
    moving = generate(TrueSystem(1.0, 0.0, 5.0, friction_N=0.5), u, 2.0, 500.0, rng, 0, 0)
    assert np.ptp(moving.x_true) > 0 and 0 < moving.info["stuck_share"] < 1
    assert t.size == rec.t.size


def test_generator_sampling_does_not_change_the_motion() -> None:
    """A coarse record is the fine one at its samples: the generator integrates on its own
    steps, so slip phases shorter than a sample interval (which ended between two output
    samples and once stopped the coarse score table) must leave no trace in the sampling.
    Tolerance 1e-6 of the travel: DOP853 at rtol 1e-9, atol 1e-12 m, interpolated linearly
    between its own points at the sticking events (measured difference: 0 at shared steps)."""
    sys_ = TrueSystem(2.0, 2000.0, 20.0, friction_N=2.0)
    u = multisine(np.random.default_rng(6001), 0.5, 15.0, 50.0)
    fine = np.arange(10000) * 0.002
    x_fine, stuck_fine = simulate_exact(sys_, u, fine)
    x_coarse, stuck_coarse = simulate_exact(sys_, u, fine[::10])
    assert 0 < stuck_coarse < 1
    assert np.max(np.abs(x_coarse - x_fine[::10])) < 1e-6 * np.ptp(x_fine)
    assert stuck_coarse == pytest.approx(stuck_fine, abs=1e-6)


def _record_7003(t_end: float = 9.5):
    """Friction record 7003 of scripts/interval_coverage.py up to ``t_end``: at 9.431 s it
    reverses for a slip shorter than DOP853's first step."""
    rng = np.random.default_rng(7003)
    friction = rng.uniform(0.02, 0.06) * 50.0  # the score table's draw (driven_scores.hidden)
    return TrueSystem(**{**SPRING, "friction_N": friction}), multisine(rng, 0.5, 15.0, 50.0)


def test_generator_finishes_a_slip_shorter_than_the_solver_step(monkeypatch) -> None:
    """The stop event of that slip fired at the phase's own start and the loop restarted
    the same phase for ever (> 14 CPU-min); now it ends in a bounded number of phases
    (217 for the 9.5 s; the stalled loop passes 1000 within seconds)."""
    import generators.driven_generator as gen
    from scipy.integrate import solve_ivp

    calls = []

    def counted(*args, **kwargs):
        calls.append(args[1][0])
        assert len(calls) < 1000, "the stick-slip loop makes no progress"
        return solve_ivp(*args, **kwargs)

    monkeypatch.setattr(gen, "solve_ivp", counted)
    x, stuck = simulate_exact(*_record_7003(), np.arange(0.0, 9.5, 0.02))
    assert 0 < stuck < 1 and np.ptp(x) > 0


@pytest.mark.slow
def test_generator_short_slip_is_the_motion_at_a_smaller_step() -> None:
    """The retried phase is the true motion: the record equals the one at a third of the
    solver's largest step (an extra 60 Hz line of zero amplitude), which needs no retry,
    to 1e-9 of the travel (DOP853 at rtol 1e-9; measured 3e-13)."""
    import generators.driven_generator as gen

    sys_, u = _record_7003()
    t = np.arange(0.0, 9.5, 0.02)
    finer = gen.Multisine(
        np.append(u.freqs_hz, 60.0), np.append(u.amps, 0.0), np.append(u.phases, 0.0)
    )
    x = simulate_exact(sys_, u, t)[0]
    assert np.max(np.abs(x - simulate_exact(sys_, finer, t)[0])) < 1e-9 * np.ptp(x)


class _Sampled:
    """The sampled force, linear between samples (what output_error drives the model by)."""

    def __init__(self, t, u, f_max):
        self.t, self.u, self.freqs_hz = t, u, np.array([f_max])

    def __call__(self, tt):
        return np.interp(tt, self.t, self.u)


@pytest.mark.parametrize(
    "term",
    [
        {"progressive_stiffness_N_per_m3": 1e5},
        # 15 N at 1.5 m/s beside C ẋ's 30 N (scripts/driven_scores.py's range); the
        # dissipative half-steps both implicit made this first order
        {"quadratic_damping_Ns2_per_m2": 7.0},
    ],
    ids=["cubic_spring", "quadratic_damping"],
)
def test_output_error_integrator_converges_to_the_exact_response(term: dict) -> None:
    """Sub-stepped Verlet against DOP853 driven by the same piecewise-linear force: second
    order in the sub-step (error ratio > 3 per halving, 4 in theory, 2 for a first-order
    scheme), < 1e-4 of the travel at 8 sub-steps (ω dt = 0.063 here)."""
    truth = {**SPRING, **term}
    rec = _record(truth, 2, duration=4.0, force=0, position=0, bias=0, drift=0)
    rng = np.random.default_rng(0)
    exact = generate(TrueSystem(**truth), _Sampled(rec.t, rec.u, 100.0), 4.0, 500.0, rng, 0, 0)
    errs = []
    for n_sub in (2, 4, 8):
        x = position_response(
            {**SPRING, **ZERO, **term, "force_bias_N": 0.0, "force_drift_N": 0.0},
            rec.u,
            0.002,
            exact.x_true[0],
            0.0,
            n_sub,
            (rec.x.min(), rec.x.max()),
            1e-6,
            1e-4,
        )
        errs.append(np.sqrt(np.mean((x - exact.x_true) ** 2)) / np.ptp(exact.x_true))
    assert errs[2] < 1e-4
    assert errs[0] / errs[1] > 3 and errs[1] / errs[2] > 3


def test_drive_without_spring_friction_named(tmp_path: Path) -> None:
    """The issue's drive (90 kg, 150 Ns/m, no spring), exact Coulomb friction hidden."""
    drive = {
        "mass_kg": 90.0,
        "stiffness_N_per_m": 0.0,
        "viscous_damping_Ns_per_m": 150.0,
        "friction_N": 0.0,
    }
    rec = _record({**drive, "friction_N": 2.5}, 3, f_hi=5.0)
    path = _write(
        tmp_path,
        rec,
        {
            "system": drive,
            "refit": ["mass_kg", "viscous_damping_Ns_per_m"],
            "sensor": {"bias_fraction": 0.01, "drift_fraction": 0.005},
        },
    )
    _case, outcome = diagnose(load_experiment(path))
    assert outcome.verdict == "explained" and outcome.chosen.name == "friction"
    fitted = outcome.chosen.result.values
    assert fitted["friction_N"] == pytest.approx(2.5, rel=0.1)
    assert fitted["mass_kg"] == pytest.approx(90.0, rel=0.02)


def test_control_nothing_missing_and_outputs(tmp_path: Path) -> None:
    rec = _record(SPRING, 4)
    path = _write(
        tmp_path,
        rec,
        {
            "system": SPRING,
            "refit": ["mass_kg"],
            "sensor": {"bias_fraction": 0.01, "drift_fraction": 0.005},
        },
    )
    summary = run_discrepancy(path, tmp_path / "out")
    assert summary["verdict"] == "nothing_missing"
    assert summary["method"] == "inverse_dynamics"
    assert summary["base_refit"]["mass_kg"] == pytest.approx(2.0, rel=0.01)
    doc = yaml.safe_load((tmp_path / "out" / "corrected_model.yaml").read_text())
    assert doc["kind"] == "driven" and doc["system"]["stiffness_N_per_m"]["value"] == 2000.0
    assert json.loads((tmp_path / "out" / "discrepancy.json").read_text())["kind"] == "driven"
    assert (tmp_path / "out" / "report.html").is_file()


def test_output_error_cubic_named_with_validation(tmp_path: Path) -> None:
    """output_error, volts: a hidden cubic spring named; validation gap shrinks."""
    truth = {**SPRING, "progressive_stiffness_N_per_m3": 8e4}
    rec = _record(truth, 5, duration=4.0)
    val = _record(truth, 6, duration=3.0)
    pd.DataFrame({"t": val.t, "u": val.u, "y": val.x}).to_csv(tmp_path / "val.csv", index=False)
    pd.DataFrame({"t": rec.t, "u": rec.u, "y": rec.x}).to_csv(tmp_path / "rec.csv", index=False)
    doc = {
        "kind": "driven",
        "method": "output_error",
        "data": "rec.csv",
        "validate": "val.csv",
        "columns": {"time_s": "t", "force_N": "u", "position_m": "y"},
        "units": {"force_N": "V", "position_m": "V"},
        "system": SPRING,
        "refit": ["mass_kg", "stiffness_N_per_m", "viscous_damping_Ns_per_m"],
        "sensor": {"bias_fraction": 0.01, "drift_fraction": 0.005},
    }
    (tmp_path / "e.yaml").write_text(yaml.safe_dump(doc), "utf-8")
    summary = run_discrepancy(tmp_path / "e.yaml", tmp_path / "out")
    assert summary["named_effect"] == "progressive_stiffness"
    assert summary["fitted"]["progressive_stiffness_N_per_m3"] == pytest.approx(8e4, rel=0.1)
    assert summary["parameter_units"]["stiffness_N_per_m"] == "V/V"
    assert summary["input_interpolation"]["method"] == "linear"  # 33 samples a period
    assert summary["parameter_units"]["initial_velocity_m_per_s"] == "V/s"
    gap = summary["validation_gap"]
    assert gap["after_raw"] < 0.3 * gap["before_raw"]


def test_mm_under_an_m_column_is_bad_input(tmp_path: Path, capsys) -> None:
    rec = _record(SPRING, 7, duration=3.0)
    path = _write(tmp_path, rec, {"system": SPRING}, scale_x=1000.0)
    with pytest.raises(InputError, match="scale") as err:
        load_experiment(path)
    assert err.value.field == "units.position_m"
    assert main(["discrepancy", str(path), "--out", str(tmp_path / "o")]) == EXIT_BAD_INPUT
    assert "mm under an m column" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"method": "magic"}, "method"),
        ({"units": {"position_m": "furlong"}}, "units.position_m"),
        ({"system": {"mass_kg": 1.0}}, "system"),
        ({"system": {**SPRING, "mas_kg": 1.0}}, "system.mas_kg"),
        ({"refit": ["colour"]}, "refit"),
        ({"rows": [10, 5]}, "rows"),
        ({"rows": [0, 10**9]}, "rows"),
        ({"sensor": {"bias_fraction": 2.0}}, "sensor.bias_fraction"),
        ({"validate": {"data": "nope.csv"}}, "validate.data"),
        ({"substeps": 0}, "substeps"),
        ({"input_interpolation": "cubic"}, "input_interpolation"),
        ({"colour": 1}, "colour"),
    ],
)
def test_bad_experiment_fields(tmp_path: Path, change: dict, field: str) -> None:
    rec = _record(SPRING, 8, duration=1.0)
    path = _write(tmp_path, rec, {"system": SPRING, **change})
    with pytest.raises(InputError) as err:
        load_experiment(path)
    assert err.value.field == field and err.value.file


def test_bad_csv_cell_names_file_line_and_column(tmp_path: Path) -> None:
    rec = _record(SPRING, 9, duration=1.0)
    path = _write(tmp_path, rec, {"system": SPRING})
    lines = (tmp_path / "drive.csv").read_text().splitlines()
    head, *rows = lines
    parts = rows[41].split(",")
    parts[1] = "12,5 N"
    rows[41] = ",".join(parts[:1]) + ',"12,5 N",' + ",".join(parts[2:])
    (tmp_path / "drive.csv").write_text("\n".join([head, *rows]) + "\n")
    with pytest.raises(InputError) as err:
        load_experiment(path)
    assert err.value.line == 43 and err.value.field == "force_N"
    assert err.value.file.endswith("drive.csv") and err.value.value == "12,5 N"


def test_silverbox_experiment_is_shipped_and_loads() -> None:
    exp = load_experiment(Path(__file__).parents[2] / "data/experiments/silverbox.yaml")
    assert exp.method == "output_error" and exp.units["position_m"] == "V"
    assert len(exp.runs[0].table) == 127400 - 40650
    assert len(exp.validation.table) == 40575 - 100


def test_free_decay_in_mm_under_an_m_column_is_bad_input(tmp_path: Path, capsys) -> None:
    """The issue's case: the shipped free decay written in mm under displacement_m used to
    run 33 s and print nothing_missing with exit 0; now exit 2 and what looks wrong."""
    root = Path(__file__).parents[2] / "data"
    table = pd.read_csv(root / "measurements/free_decay_friction.csv")
    table["displacement_m"] *= 1000.0
    table.to_csv(tmp_path / "decay.csv", index=False)
    doc = yaml.safe_load((root / "experiments/free_decay_friction.yaml").read_text())
    doc["data"] = "decay.csv"
    (tmp_path / "decay.yaml").write_text(yaml.safe_dump(doc), "utf-8")
    assert main(["discrepancy", str(tmp_path / "decay.yaml"), "--out", str(tmp_path / "o")]) == (
        EXIT_BAD_INPUT
    )
    err = capsys.readouterr().err
    assert "units.displacement_m" in err and "mm under an m column" in err
    doc["units"] = {"displacement_m": "mm"}
    (tmp_path / "decay.yaml").write_text(yaml.safe_dump(doc), "utf-8")
    assert load_experiment(tmp_path / "decay.yaml").runs[0].table["displacement_m"].max() < 0.1


def test_compiled_dissipative_part_is_the_project_law() -> None:
    from panto_doe.discrepancy.driven.law import smooth_force
    from panto_doe.discrepancy.verlet import analytic_dissipative

    values = {**SPRING, **ZERO, "quadratic_damping_Ns2_per_m2": 7.0, "friction_N": 0.0}
    v = np.linspace(-2.0, 2.0, 41)
    law = smooth_force(values, np.zeros_like(v), v, 1e-4) - smooth_force(
        values, np.zeros_like(v), np.zeros_like(v), 1e-4
    )
    mine = np.array([analytic_dissipative(x, 20.0, 7.0, 0.0, 1e-3)[0] for x in v])
    np.testing.assert_allclose(mine, law, rtol=1e-12, atol=1e-12)


def test_output_error_friction_follows_exact_sticking() -> None:
    """Regularised friction (v_reg = 10⁻³ of the velocity range), linearly implicit steps,
    against DOP853 with exact Coulomb sticking, same piecewise-linear force: < 1 % of travel."""
    truth = {**SPRING, "friction_N": 3.0}
    rec = _record(truth, 11, duration=3.0, force=0, position=0, bias=0, drift=0)
    rng = np.random.default_rng(0)
    exact = generate(TrueSystem(**truth), _Sampled(rec.t, rec.u, 100.0), 3.0, 500.0, rng, 0, 0)
    v_range = np.ptp(np.gradient(exact.x_true, 0.002))
    x = position_response(
        {**SPRING, **ZERO, "friction_N": 3.0, "force_bias_N": 0.0, "force_drift_N": 0.0},
        rec.u,
        0.002,
        exact.x_true[0],
        0.0,
        8,
        (rec.x.min(), rec.x.max()),
        1e-3 * v_range,
        1e-4,
    )
    assert np.sqrt(np.mean((x - exact.x_true) ** 2)) < 0.01 * np.ptp(exact.x_true)


def _script(name: str):
    """A module of scripts/ (they are not a package)."""
    path = Path(__file__).resolve().parents[2] / "scripts" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_bandlimited_force_removes_the_input_hold_error_at_50_hz() -> None:
    """scripts/driven_input_hold.py at 50 Hz (≈ 3 samples per period of the force's band
    edge), true parameters: the linear hold leaves several times the position noise; the
    band-limited reconstruction at most 0.2 × — an error e adds e² to the residual's
    variance, at 0.2 σ 2 % to its RMS, below what the noise estimate resolves."""
    rms = _script("driven_input_hold").misfit(50.0)
    assert rms["linear"] > 5.0
    assert rms["bandlimited"] < 0.2


def test_coarse_record_gets_the_bandlimited_force_unless_declared(tmp_path: Path) -> None:
    """The rule: band-limited below 20 samples per period of the force's 99 % bandwidth."""
    rec = _record(SPRING, 12, duration=4.0)
    path = _write(tmp_path, rec, {"system": SPRING, "method": "output_error"})
    exp = load_experiment(path)
    assert input_interpolation(exp, rec.u, 0.002)[0] == "linear"  # 500 Hz: 33 a period
    assert input_interpolation(exp, rec.u[::10], 0.02)[0] == "bandlimited"  # 50 Hz: 3.3
    path = _write(tmp_path, rec, {"system": SPRING, "input_interpolation": "linear"})
    assert input_interpolation(load_experiment(path), rec.u[::10], 0.02)[0] == "linear"


def _score_table_case():
    """``run_case`` of scripts/driven_scores.py: a case exactly as the score table runs it."""
    return _script("driven_scores").run_case


def test_score_table_cells_keep_their_seeds_when_selected() -> None:
    """``--effects`` selects cells without renumbering them: the preload cell alone runs the
    records 5300… of the full table (it ran friction's 5000… before), an unknown cell is
    refused with the allowed names."""
    scores = _script("driven_scores")
    args = scores.argparse.Namespace(
        effects="preload,end_stop",
        seeds=2,
        controls=1,
        method="output_error",
        fs=500.0,
        seed_offset=0,
    )
    assert [c[:2] for c in scores._cases(args)] == [
        ("preload", 5300),
        ("end_stop", 5400),
        ("control", 6000),
        ("preload", 5301),
        ("end_stop", 5401),
    ]
    with pytest.raises(SystemExit, match="unknown preloads; allowed: friction"):
        scores._cases(scores.argparse.Namespace(**{**vars(args), "effects": "preloads"}))


@pytest.mark.slow
@pytest.mark.parametrize(("hidden", "seed"), [("friction", 5000), ("control", 6000)])
def test_output_error_score_table_cases_at_500_hz(hidden: str, seed: int) -> None:
    """Two cases of the output_error score table at 500 Hz (≈ 62 samples per period): the
    hidden friction named alone, the control nothing_missing."""
    row = _score_table_case()((hidden, seed, "output_error", 500.0))
    assert row["correct"] == 1, row


@pytest.mark.slow
def test_output_error_score_table_control_at_50_hz() -> None:
    """The coarse control (≈ 6 samples per period) is nothing_missing: the force between
    samples reconstructed band-limited (with the linear hold it was unexplained)."""
    row = _score_table_case()(("control", 6000, "output_error", 50.0))
    assert row["verdict"] == "nothing_missing", row
