"""The reduced (modal) FE line against the full FE line it reduces (docs/fe_modal.md).

Fast: the modal basis itself — orthonormal modes, the static flexibility of the full line at
the contact (modes plus residual) and at the droppers (the dropper shapes), the cut-off rule,
the exact step coefficients, the kernel's laws equal to the full line's.
Slow: whole runs of both lines in the same band, each at its verified step: the EN 50318
reference at 250 and 300 km/h agrees in its 16 quantities and its contact-loss verdict, the
slack droppers at 300 km/h (droppers go slack there), the double pantograph.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from panto_doe.model import RunConditions, load_parameter_set
from panto_doe.model.assembly import SensorSeries, build_model
from panto_doe.model.catenary import fe, fe_modal, modal_steps
from panto_doe.model.exudyn_loader import load_exudyn
from panto_doe.model.forces import NUMPY_MATH, smooth_ramp
from panto_doe.model.simulate import compute_metrics, run_model, simulate
from panto_doe.model.time_steps import verified_step_s

PARAMS = load_parameter_set("en50318_2002_reference")
MODAL = PARAMS.with_catenary_kind("fe_modal")
CP = MODAL.catenary
BAND_HZ = 20.0  # both lines in the same band (EN 50318's 0-20 Hz), each at its verified step
WALL_LIMIT_S = 3600.0  # a run's wall-time guard: a loaded machine runs these at 1/10 speed


@pytest.fixture(scope="module")
def short_line() -> fe_modal.ModalLine:
    return fe_modal.modal_line(CP, 3, 40.0)


def test_modes_are_mass_normalised_and_diagonalise_the_taut_line(short_line):
    line = short_line
    m = line.design.mesh
    K = fe.taut_stiffness(CP, m, line.design.matrices.K)
    phi = line.shapes
    np.testing.assert_allclose(phi.T @ (line.design.matrices.M @ phi), np.eye(phi.shape[1]),
                               atol=1e-9)  # fmt: skip
    stiffness = phi.T @ (K @ phi)
    # 1e-6 of the largest ω²: the Ritz eigenproblem's round-off on (2π·150 Hz)² ~ 1e6
    np.testing.assert_allclose(stiffness, np.diag(line.omega_rad_per_s**2),
                               atol=1e-6 * stiffness.max())  # fmt: skip


@pytest.mark.parametrize("x_m", [1.5 * CP.span_length_m, 2.0 * CP.span_length_m - 0.4])
def test_modes_plus_residual_give_the_full_lines_static_flexibility(short_line, x_m):
    line = short_line
    e, N = fe._element_at(line.design.mesh, x_m)
    rows = 4 * e + np.array([fe.CW_W, fe.CW_T, 4 + fe.CW_W, 4 + fe.CW_T])
    phi = N @ line.shapes[rows]
    modal = float(np.sum(phi**2 / line.omega_rad_per_s**2))
    residual = float(N @ line.residual_flexibility[e] @ N)
    full = float(fe.elasticity_m_per_N(CP, 3, np.array([x_m]))[0])
    print(f"x = {x_m} m: modes {1e3 * modal:.4f} + residual {1e3 * residual:.4f} mm/N, "
          f"full {1e3 * full:.4f} mm/N")  # fmt: skip
    assert residual > 0  # the kept modes alone are stiffer than the line
    # 1e-9: the same static solve, split into modes and residual (round-off only)
    assert modal + residual == pytest.approx(full, rel=1e-9)


def test_dropper_shapes_hold_a_dropper_tension_exactly(short_line):
    # the static stretch of every dropper under a unit tension pair in one dropper, from the
    # modes, equals the full line's (the dropper shapes are in the basis); the modes of the
    # taut line alone miss most of it (the wires parting at a slack dropper)
    line = short_line
    m = line.design.mesh
    K = fe.taut_stiffness(CP, m, line.design.matrices.K)
    free = fe.free_coordinates(m)
    nodes = 4 * line.design.dropper_nodes
    loads = np.zeros((m.n_coordinates, len(nodes)))
    loads[nodes + fe.CW_W, np.arange(len(nodes))] = 1.0
    loads[nodes + fe.MW_W, np.arange(len(nodes))] = -1.0
    solved = np.zeros_like(loads)
    solved[free] = spla.splu(K[free][:, free].tocsc()).solve(loads[free])
    full = solved[nodes + fe.MW_W] - solved[nodes + fe.CW_W]  # stretch per unit tension pair
    d = line.dropper_shapes
    modal = -(d / line.omega_rad_per_s**2) @ d.T  # generalised force of a pair: −dᵀ
    # 1e-8 of the diagonal: the same static answer through the Ritz basis (round-off only)
    np.testing.assert_allclose(modal, full, atol=1e-8 * np.abs(np.diag(full)).max())


def test_cutoff_is_the_band_ahead_of_the_contact_with_margin():
    # contact wire (the slower): c = sqrt(20 000 N / 1.35 kg/m) = 121.72 m/s; at 300 km/h
    # (83.33 m/s) a 20 Hz band reaches 20 · 121.72 / 38.38 = 63.4 Hz ahead of the contact;
    # with the 1.72 margin 109.1 Hz; at 250 km/h (69.44 m/s) 46.6 Hz, with margin 80.1 Hz
    assert fe_modal.cutoff_hz(CP, 300 / 3.6, 20.0) == pytest.approx(109.09, abs=0.01)
    assert fe_modal.cutoff_hz(CP, 250 / 3.6, 20.0) == pytest.approx(80.10, abs=0.01)
    assert fe_modal.cutoff_hz(CP, 300 / 3.6, 0.0) == math.inf  # raw: every mode
    assert fe_modal.cutoff_hz(CP, 130.0, 20.0) == math.inf  # faster than the waves


def test_wake_cutoff_is_the_band_the_leading_pantograph_leaves_behind():
    # a trailing pantograph: the leading one's force matters up to 20 (c + v)/(c - v) Hz,
    # at 300 km/h 20 · 205.05 / 38.38 = 106.8 Hz; the cut-off of that band is 109.09 Hz
    # times the same factor 5.342: 582.8 Hz (at 250 km/h 80.10 · 3.657 = 292.9 Hz)
    assert fe_modal.wake_cutoff_hz(CP, 300 / 3.6, 20.0) == pytest.approx(582.8, abs=0.1)
    assert fe_modal.wake_cutoff_hz(CP, 250 / 3.6, 20.0) == pytest.approx(292.9, abs=0.1)
    assert fe_modal.wake_cutoff_hz(CP, 300 / 3.6, 0.0) == math.inf


def test_compiled_laws_are_the_full_lines():
    # the kernel's dropper ramp and Hermite functions are the ones the full line uses
    w = fe.DROPPER_SMOOTHING_M
    for x in np.linspace(-3 * w, 3 * w, 61):
        assert modal_steps.smooth_ramp(x, w) == pytest.approx(float(smooth_ramp(NUMPY_MATH, x, w)))
    for xi in np.linspace(0.0, 1.0, 11):
        np.testing.assert_allclose(modal_steps.hermite(xi, 0.5), fe.hermite(xi, 0.5), atol=1e-15)


def test_a_dropper_is_slack_exactly_where_it_carries_no_tension():
    # the slack count of both lines (fe.dropper_slack) is the zero-force region of the law
    # both use: a dropper inside the smoothing ramp still carries tension, not slack
    w = fe.DROPPER_SMOOTHING_M
    stretch = np.linspace(-3 * w, 3 * w, 601)
    force = np.array([float(smooth_ramp(NUMPY_MATH, s, w)) for s in stretch])
    np.testing.assert_array_equal(fe.dropper_slack(stretch), force == 0.0)
    assert not fe.dropper_slack(-0.5 * w)  # grazing: stretched below zero, still in tension


def test_step_coefficients_are_the_exact_solution_of_an_undamped_mode():
    # closed forms of η̈ + ω² η = f over a step h from rest: f constant F gives
    # F (1 - cos ωh)/ω²; f rising from 0 to F gives F (1 - sin(ωh)/(ωh))/ω²; free motion
    # is the rotation (cos, sin/ω; -ω sin, cos)
    omega, h = np.array([3.0, 400.0]), 5e-4
    p11, p12, p21, p22, a0, a1, b0, b1 = fe_modal.step_coefficients(omega, np.zeros(2), h)
    np.testing.assert_allclose(p22, p11, rtol=1e-12)  # undamped: the same cosine
    wh = omega * h
    np.testing.assert_allclose(p11, np.cos(wh), rtol=1e-12)
    np.testing.assert_allclose(p12, np.sin(wh) / omega, rtol=1e-12)
    np.testing.assert_allclose(p21, -omega * np.sin(wh), rtol=1e-12)
    np.testing.assert_allclose(a0 + a1, (1 - np.cos(wh)) / omega**2, rtol=1e-9)
    np.testing.assert_allclose(a1, (1 - np.sin(wh) / wh) / omega**2, rtol=1e-7)
    np.testing.assert_allclose(b0 + b1, np.sin(wh) / omega, rtol=1e-9)
    # 1e-12, 1e-9, 1e-7: expm's round-off on terms of size 1, (ωh)², (ωh)³ relative


def test_the_kind_is_chosen_by_name():
    assert MODAL.catenary_kind == "fe_modal"
    assert PARAMS.catenary_kind == "fe"


# -- whole runs against the full line (slow) --------------------------------------------------

KEYS = ("mean_N", "std_N", "stat_max_N", "stat_min_N", "max_N", "min_N")


def _slack_droppers(params, run) -> tuple[dict, np.ndarray]:
    """A run and which droppers are slack at each sample (samples × droppers, bool).

    The full line gets a node sensor at each dropper (its coordinates give the stretch); the
    reduced line records its slack droppers at every step.
    """
    exu = load_exudyn()  # the project's (fast) module: a plain import first loads another

    model = build_model(params, run)
    try:
        mbs, cp = model.mbs, params.catenary
        design = fe.static_design(cp, run.n_spans)
        full = params.catenary_kind == "fe"
        if full:
            n0 = int(mbs.GetSensor(model.sensors["support_0"])["nodeNumber"])
            for node in design.dropper_nodes:  # the line's nodes are added consecutively
                model.sensors[f"dropper_{node}"] = mbs.AddSensor(
                    exu.itemInterface.SensorNode(
                        nodeNumber=n0 + int(node),
                        outputVariableType=exu.OutputVariableType.Coordinates,
                        storeInternal=True,
                        writeToFile=False,
                    )
                )
            mbs.Assemble()
        ts = run_model(model)
        if full:
            series = SensorSeries(mbs, model.sensors)
            q = np.stack([series(f"dropper_{n}")[:, 1:] for n in design.dropper_nodes], axis=1)
            length = cp.encumbrance_m + q[:, :, fe.MW_W] - q[:, :, fe.CW_W]
            return ts, fe.dropper_slack(length - design.dropper_unstretched_m)
        (stepper,) = [k for k in model.keep_alive if isinstance(k, fe_modal._ModalStepper)]
        slack = np.zeros((len(ts["time_s"]), len(design.dropper_nodes)), dtype=bool)
        for row, step in enumerate(stepper.steps_at(np.asarray(ts["time_s"]))):
            slack[row, stepper.slack_at.get(int(step), [])] = True
        return ts, slack
    finally:
        model.reset()


_RUNS: dict[tuple[str, float], tuple[dict, np.ndarray]] = {}


def _run(
    params,
    speed_kmh: float,
    trailing_m: tuple[float, ...] = (),
    step_band_hz: float | None = BAND_HZ,
) -> RunConditions:
    """The EN 50318 reference run (10 spans, 0-20 Hz) at the line's own step verified for
    ``step_band_hz`` (None: the model's default step)."""
    step = None if step_band_hz is None else verified_step_s(params.catenary_kind, step_band_hz)
    return RunConditions.from_dict(
        {"speed_kmh": speed_kmh, "n_spans": 10, "time_step_s": step, "lowpass_hz": BAND_HZ,
         "time_limit_s": WALL_LIMIT_S, "trailing_pantographs_m": list(trailing_m)}
    )  # fmt: skip


def _assert_agree(full: dict, reduced: dict, label: str) -> None:
    """Each of F_m, σ, F_m ± 3σ, actual max and min within 1 % (of F_m near zero) and the
    same contact-loss verdict."""
    mean = full["mean_N"]
    for key in KEYS:
        a, b = full[key], reduced[key]
        print(f"{label} {key}: full {a:.3f}, reduced {b:.3f} ({100 * (b / a - 1):+.2f} %)")
    for key in KEYS:
        # 1 %: the tolerance on each quantity, of its own value; a value within
        # 10 % of F_m of zero (F_m - 3 sigma at 300 km/h: -4.6 N, the difference of two
        # near-equal numbers) has no relative error to speak of: 1 % of F_m there
        value = full[key]
        scale = abs(value) if abs(value) > 0.1 * mean else mean
        assert abs(reduced[key] - value) <= 0.01 * scale, (label, key)
    assert (full["loss_share"] > 0) == (reduced["loss_share"] > 0), label  # EN 50318: none


def _reference_run(line: str, speed_kmh: float) -> tuple[dict, np.ndarray]:
    """Metrics and dropper stretch of the EN 50318 reference on one line (run once)."""
    if (line, speed_kmh) not in _RUNS:
        params = PARAMS if line == "fe" else MODAL
        run = _run(params, speed_kmh)
        ts, stretch = _slack_droppers(params, run)
        offsets = {"head": 0.0}
        metrics = compute_metrics(ts, CP.span_length_m, run.eval_spans, BAND_HZ, offsets)
        _RUNS[line, speed_kmh] = metrics, stretch
    return _RUNS[line, speed_kmh]


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh", [250.0, 300.0])
def test_en50318_reference_agrees_with_the_full_line(speed_kmh):
    full, reduced = _reference_run("fe", speed_kmh)[0], _reference_run("fe_modal", speed_kmh)[0]
    _assert_agree(full["total"], reduced["total"], f"{speed_kmh:g} km/h")
    uplift = (full["uplift_at_support_max_mm"], reduced["uplift_at_support_max_mm"])
    print(f"uplift: full {uplift[0]:.3f} mm, reduced {uplift[1]:.3f} mm")
    assert abs(uplift[1] - uplift[0]) <= 0.5  # mm: the tolerance on the uplift


@pytest.mark.slow
def test_double_pantograph_agrees_with_the_full_line():
    # the EN 50318 reference at 300 km/h with a second pantograph 200 m behind the first
    # (two pantographs of one train; the trailing one meets the line the leading one left
    # oscillating): each contact point's statistics. The reduced line keeps the modes up to
    # the wake cut-off (fe_modal.wake_cutoff_hz: 583 Hz, 2 600 of the 2 640; with the dropper
    # shapes the whole space), so its default step is the one verified for every mode (the
    # unfiltered row, fe_modal.step_band_hz); the leading one's force matters up to
    # 20 (c + v)/(c - v) = 107 Hz, whose actual minimum the band's step (1e-3 s) misses by 1.3 %
    full = simulate(PARAMS, _run(PARAMS, 300.0, (200.0,))).metrics
    reduced_run = simulate(MODAL, _run(MODAL, 300.0, (200.0,), step_band_hz=None))
    assert reduced_run.run.time_step_s == verified_step_s(MODAL.catenary_kind, 0.0)
    reduced = reduced_run.metrics
    results = [full, reduced]
    names = [k for k in results[0] if k not in ("total",) and isinstance(results[0][k], dict)]
    assert len(names) == 2
    for name in names:
        _assert_agree(results[0][name], results[1][name], f"double, {name}")


@pytest.mark.slow
def test_slack_droppers_agree_at_300kmh():
    # the EN 50318 reference at 300 km/h: droppers next to the contact go slack as the
    # pantograph lifts the contact wire past them (its contact-force statistics: above);
    # slack is carrying no tension (fe.dropper_slack), on both lines
    full_s, modal_s = _reference_run("fe", 300.0)[1], _reference_run("fe_modal", 300.0)[1]
    full_slack, modal_slack = full_s.any(axis=0), modal_s.any(axis=0)
    most = (full_s.sum(axis=1).max(), modal_s.sum(axis=1).max())
    print(f"slack droppers: full {full_slack.sum()}, reduced {modal_slack.sum()}; "
          f"most at once: full {most[0]}, reduced {most[1]}")  # fmt: skip
    assert full_slack.sum() > 0  # the case does slacken droppers
    assert modal_slack.sum() == full_slack.sum()
    assert most[1] == most[0]
