"""The full 3D WBL88 model against an independent model of the same pantograph.

The reference (:mod:`wbl88_reference`) derives the frame's geometry from its design rules,
reduces the frame, head and strips to their five degrees of freedom and integrates its own
equations of motion with scipy; it imports nothing of ``panto_doe`` and shares no force
law, geometry or solver with the Exudyn model. Both are driven by the same prescribed
contact-wire height above each strip (the lumped line's quasi-static shape under the static
force, ``Pantograph.wire_m``): the Exudyn model's catenary masses are held on it by a
coordinate constraint, so what is compared is the pantograph alone — frame, head, strips,
suspensions, contact, stagger.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import wbl88_reference as ref

from panto_doe.model import RunConditions, load_parameter_set
from panto_doe.model.assembly import build_model
from panto_doe.model.pantograph.wbl88_geometry import frame_geometry
from panto_doe.model.run import DEFAULT_OUTPUT_PERIOD_S
from panto_doe.model.simulate import run_model
from panto_doe.model.time_steps import verified_step_s

SET = "larsson_drugge_table1"
#: two speeds: one with contact kept throughout, one with short losses after the poles
SPEEDS_KMH = (160.0, 250.0)
TRAVEL_SPANS = 1.2  # from a pole past the next one: both stiff poles and 6 dropper bays


def _params():
    return load_parameter_set(SET)


def test_frame_design_rules_give_the_model_geometry() -> None:
    """The hinge points the model builds are the ones its stated design rules give
    (E above A, a vertical head path, a level head to first order), re-derived in closed
    form; the model solves the same rules with root finders."""
    fr = _params().frame
    mine, model = ref.design(fr), frame_geometry(fr)
    # 1e-8 m: the model's root finders stop at xtol ~1e-10; the closed forms are exact
    # to rounding
    for name in ("A2", "B", "D", "E", "G", "H"):
        assert np.asarray(getattr(mine, name)) == pytest.approx(getattr(model, name), abs=1e-8)
    assert mine.rod_m == pytest.approx(model.coupling_rod_length_m, abs=1e-8)
    assert mine.link_m == pytest.approx(model.levelling_link_length_m, abs=1e-8)
    assert mine.theta2_rad == pytest.approx(model.theta2_rad, abs=1e-10)


def test_reference_kinematics_keep_the_design_properties() -> None:
    """The reference's closed loops reproduce the design: at the working angle the head
    pivot moves vertically and the head does not pitch, and its interpolated
    configuration is the closed form's."""
    frame = ref.Frame(_params())
    cd = frame.state(frame.g.theta1_rad)[1]
    # 1e-9: the Chebyshev interpolant of a smooth closed form (its measured error ~1e-14
    # on the configuration) differentiated twice
    assert cd[0] == pytest.approx(0.0, abs=1e-9)  # dx_E/dθ1
    assert cd[2] == pytest.approx(0.0, abs=1e-9)  # dφ/dθ1
    for dtheta in (-0.1, 0.03):
        theta = frame.g.theta1_rad + dtheta
        # 1e-11: interpolation error of 32 Chebyshev nodes on a smooth function of θ1
        assert frame.state(theta)[0] == pytest.approx(frame._config(theta), abs=1e-11)


def test_reference_starts_in_static_equilibrium() -> None:
    """At the built state (static compression, contact carrying the static force, at rest)
    the frame and the strips' heave do not accelerate: uplift = weights + contact forces.
    Only the strips roll, under the contact's lateral offset (the stagger at the pole)."""
    params = _params()
    panto = ref.Pantograph(params, 200.0)
    y0 = np.zeros(10)
    y0[0] = panto.frame.g.theta1_rad
    acc = panto.rhs(0.0, y0)[5:]
    # 1e-9 (rad/s², m/s²): rounding of forces of ~100 N over masses of ~10 kg
    assert acc[[0, 1, 3]] == pytest.approx(0.0, abs=1e-9)
    hd = params.head
    roll_inertia = hd.strip_mass_kg * (hd.strip_length_m**2 + ref.STRIP_SECTION_M**2) / 12
    for k, x in enumerate((0.5 * hd.strip_spacing_m, -0.5 * hd.strip_spacing_m)):
        moment = -panto.static_N * panto.line.zigzag_m(x)  # contact force at the stagger
        # rel 1e-9: rounding (the head does not pitch at rest, so nothing else enters)
        assert acc[2 + 2 * k] == pytest.approx(moment / roll_inertia, rel=1e-9)


def _exudyn_on_prescribed_wire(params, panto, speed_kmh: float, step_s: float, end_s: float):
    """The Exudyn model with each catenary mass held on the prescribed wire height."""
    from exudyn import itemInterface as ii  # deferred: exudyn (a model-side import)

    run = RunConditions(
        speed_kmh=speed_kmh, n_spans=3, eval_spans=(1, 2), lowpass_hz=0, time_step_s=step_s
    )
    model = build_model(params, run)
    mbs = model.mbs
    ground = mbs.AddMarker(
        ii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(ii.NodePointGround()), coordinate=0)
    )
    for i, contact in enumerate(model.contacts):
        sensor = mbs.GetSensor(model.sensors[f"{contact.name}_catenary_w"])
        w_marker = mbs.AddMarker(
            ii.MarkerNodeCoordinate(nodeNumber=sensor["nodeNumber"], coordinate=0)
        )

        def wire(mbs_, t, item, offset, i=i):
            return panto.wire_m(i, t)

        model.keep_alive.append(wire)
        mbs.AddObject(
            ii.ObjectConnectorCoordinate(markerNumbers=[ground, w_marker], offsetUserFunction=wire)
        )
    mbs.Assemble()
    model.travel_m = run.speed_m_per_s * end_s  # run for end_s instead of the window
    try:
        return run_model(model)
    finally:
        model.reset()


def _signals(columns: dict) -> dict[str, np.ndarray]:
    return {
        "head_height_m": columns["head_height_m"],
        **{f"strip_height_{s}_m": columns[f"strip_height_{s}_m"] for s in ref.Pantograph.STRIPS},
        **{f"contact_force_{s}_N": columns[f"contact_force_{s}_N"] for s in ref.Pantograph.STRIPS},
    }


def _reference_signals(solution: ref.Solution) -> dict[str, np.ndarray]:
    return {
        "head_height_m": solution.head_height_m,
        **{f"strip_height_{s}_m": solution.strip_height_m[s] for s in ref.Pantograph.STRIPS},
        **{f"contact_force_{s}_N": solution.contact_force_N[s] for s in ref.Pantograph.STRIPS},
    }


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh", SPEEDS_KMH)
def test_full_model_matches_independent_reference(speed_kmh: float) -> None:
    """Head height, both strip heights and both contact forces of the Exudyn WBL88 follow
    the independent model sample by sample, and converge on it as the step is refined."""
    params = _params()
    panto = ref.Pantograph(params, speed_kmh)
    # a whole number of output periods, so both steps end on the same sample
    period = DEFAULT_OUTPUT_PERIOD_S
    end_s = (
        math.ceil(TRAVEL_SPANS * params.catenary.span_length_m / (speed_kmh / 3.6) / period)
        * period
    )
    step = verified_step_s("lumped", 0.0)  # the default step of an unfiltered run
    coarse = _exudyn_on_prescribed_wire(params, panto, speed_kmh, step, end_s)
    fine = _exudyn_on_prescribed_wire(params, panto, speed_kmh, step / 2, end_s)
    assert np.allclose(fine["time_s"], coarse["time_s"], rtol=0, atol=1e-9)  # same samples
    solution = panto.solve(coarse["time_s"], rtol=1e-9)
    mine = _reference_signals(solution)
    for name, exu in _signals(coarse).items():
        scale = float(np.ptp(mine[name]))
        error = float(np.max(np.abs(exu - mine[name])))
        error_fine = float(np.max(np.abs(_signals(fine)[name] - mine[name])))
        print(
            f"{speed_kmh:.0f} km/h {name}: range {scale:.4g}, max |Exudyn - reference| "
            f"{error:.3g} at h, {error_fine:.3g} at h/2"
        )
        # 1 % of the signal's range: the verification target of the reduced model's check
        # (test_verification.py), now sample by sample
        assert error <= 0.01 * scale, name
        # the difference is the generalized-α step error: second order, so halving the step
        # quarters it; ≤ 1/2 leaves room for the contact onset's kink (C¹ only)
        assert error_fine <= 0.5 * error, name
    losses = {s: float(np.mean(solution.contact_force_N[s] == 0.0)) for s in panto.STRIPS}
    print(f"{speed_kmh:.0f} km/h contact loss share (reference): {losses}")
