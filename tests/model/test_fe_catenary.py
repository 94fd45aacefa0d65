"""Verification of the finite-element catenary, on a short line.

Against computations independent of the model's own output:

- the static design (dropper forces, dropper unstretched lengths) against the separately
  written finite-difference reference ``tests/model/catenary_reference.py``;
- the presag held by the assembled Exudyn system (gravity, dropper rest lengths, spring
  preloads) in an Exudyn static solve;
- the static elasticity against the FD reference, from ``fe.elasticity_m_per_N`` and from
  an Exudyn static solve with a point force;
- the wave speed of a pulse on the contact wire (own Newmark integration of fe.matrices)
  against sqrt(T/ρ);
- bad inputs → InputError naming the field.

The slow convergence and discrimination runs at 300 km/h: tests/model/test_fe_convergence.py.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import catenary_reference
import numpy as np
import pytest
import scipy.sparse.linalg as spla

from panto_doe.errors import InputError
from panto_doe.model import RunConditions, load_parameter_set
from panto_doe.model.assembly import build_model
from panto_doe.model.catenary import fe
from panto_doe.model.parameters import PARAMETER_SET_DIR
from panto_doe.model.simulate import solver_settings

cr = catenary_reference

SET = "en50318_2002_reference"
PARAMS = load_parameter_set(SET)
CP = PARAMS.catenary
L = CP.span_length_m
N_DROP = len(CP.dropper_positions_m)
N_SPANS = 4  # short line: spans 1 and 2 are interior spans with interior supports


def _ref_dict(cp: fe.FECatenary) -> dict:
    """The FD reference's dict API takes the FE block's field names as they are."""
    d = dataclasses.asdict(cp)
    missing = [k for k in cr.REQUIRED_KEYS if k not in d]
    assert not missing, f"reference keys without an FE field: {missing}"
    return d


# -- 1. static design vs the FD reference -----------------------------------------------------


# the set's element length (what runs) and 0.25 m (the FE converges to the FD answer:
# measured first-dropper force error vs FD dx -> 0 at 1 / 0.5 / 0.25 m: 1.5 / 0.35 / 0.05 %;
# MW height, hence dropper length: 2.5 / 0.6 / 0.1 mm: the 1 m Hermite elements do not
# resolve the ~0.1 m bending boundary layer, sqrt(EI/T), at the supports)
@pytest.mark.parametrize("element_length_m", [CP.element_length_m, 0.25])
def test_static_design_matches_fd_reference(element_length_m):
    cp = dataclasses.replace(CP, element_length_m=element_length_m)
    ref = cr.static_design(_ref_dict(cp), 3)  # FD, dx = 0.05 m
    des = fe.static_design(cp, 3)
    span = ref["dropper_span"] == 1  # the interior span of a 3-span line
    f_ref, f_fe = ref["dropper_force_N"][span], des.dropper_force_N[N_DROP : 2 * N_DROP]
    l_ref = ref["dropper_unstretched_length_m"][span]
    l_fe = des.dropper_unstretched_m[N_DROP : 2 * N_DROP]
    np.testing.assert_allclose(des.mesh.x_m[des.dropper_nodes[N_DROP : 2 * N_DROP]],
                               ref["dropper_x_m"][span])  # fmt: skip
    df = np.abs(f_fe / f_ref - 1)
    dl = np.abs(l_fe - l_ref)
    print(
        f"element {element_length_m} m: dropper force max rel. diff {100 * df.max():.3f} % "
        f"(dropper {df.argmax() + 1}), unstretched length max diff {1e3 * dl.max():.3f} mm"
    )
    # 1 %: the FD reference's own error at dx = 0.05 m is 0.1 % (first dropper, measured
    # against dx -> 0); the rest is left for the FE discretisation. A wrong load path (a
    # clamp plus half-dropper mass missing: 2.1 N of 57-72 N, 3-4 %) fails it.
    assert df.max() < 0.01
    # 1 mm: the issue's presag tolerance; the droppers cut to these lengths set the presag,
    # so a length error of more than 1 mm is a presag error of the real line of that size.
    # (FD's own error at dx = 0.05 m: 0.15 mm.)
    assert dl.max() < 1e-3


# -- 2. presag held by the Exudyn model (static solve) ---------------------------------------


def _static_solve(extra_load: tuple[float, float] | None = None) -> tuple[fe.Mesh, np.ndarray]:
    """Exudyn static equilibrium of the built 4-span model; returns the mesh and all node
    coordinates (rows: mesh nodes, columns: CW w, θ, MW w, θ).

    The train speed is tiny: Exudyn's static solver calls PreStep at its load-step time
    t = 1 s, which would move the contact point by v·1 s (83 m at 300 km/h). The contact
    loads are Python user functions that Exudyn's analytic Jacobian omits (Newton then
    oscillates between contact and loss), hence system-wide numerical differentiation.
    ``extra_load = (x_m, force_N)``: an upward constant force on the CW node at x_m.
    """
    import exudyn as exu

    run = RunConditions(speed_kmh=1e-3, n_spans=N_SPANS, eval_spans=(1, 3))
    model = build_model(PARAMS, run)
    try:
        mbs = model.mbs
        m = fe.mesh(CP, N_SPANS)
        n0 = int(mbs.GetSensor(model.sensors["support_0"])["nodeNumber"])
        # the line's nodes are added consecutively: check against every support sensor
        for i in np.flatnonzero(m.support >= 0):
            sensor = model.sensors[f"support_{m.support[i]}"]
            assert int(mbs.GetSensor(sensor)["nodeNumber"]) == n0 + i
        if extra_load is not None:
            i = int(np.argmin(np.abs(m.x_m - extra_load[0])))
            assert abs(m.x_m[i] - extra_load[0]) < 1e-9  # a mesh node: the load is nodal
            marker = mbs.AddMarker(
                exu.itemInterface.MarkerNodeCoordinate(nodeNumber=n0 + i, coordinate=fe.CW_W)
            )
            mbs.AddLoad(exu.itemInterface.LoadCoordinate(markerNumber=marker, load=extra_load[1]))
            mbs.Assemble()
        s = solver_settings(model.run, 1.0, model)
        s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        s.staticSolver.newton.numericalDifferentiation.doSystemWideDifferentiation = True
        s.staticSolver.verboseMode = 0
        assert exu.SolveStatic(mbs, s, showHints=False)
        coords = exu.OutputVariableType.Coordinates
        q = np.array([mbs.GetNodeOutput(n0 + i, coords) for i in range(len(m.x_m))])
        return m, q
    finally:
        model.reset()


@pytest.fixture(scope="module")
def static_base():
    return _static_solve()


def test_exudyn_static_state_holds_the_design_presag(static_base):
    m, q = static_base
    span = np.floor(m.x_m / L + 1e-9).astype(int)
    # the pantograph pushes with 115 N at x = 1 m (span 0): check spans 1..3 only
    far = m.dropper & (span >= 1)
    err = q[far, fe.CW_W] - fe.design_height_m(CP, m.x_m[far])
    print(f"CW at droppers of spans 1-3 vs design: max |error| {1e3 * np.abs(err).max():.4f} mm")
    # 1 mm: the issue's presag tolerance. The design holds only if the Exudyn system's
    # gravity, dropper rest lengths, spring preloads and anchors are those of the design; the
    # pantograph's 115 N at x = 1 m adds ~0.15 mm in span 1 (linear solve of fe.matrices).
    assert np.abs(err).max() < 1e-3
    supports = (m.support >= 1) & (m.support < N_SPANS)
    print(f"CW at interior supports: {np.round(1e3 * q[supports, fe.CW_W], 4)} mm")
    assert np.abs(q[supports, fe.CW_W]).max() < 1e-3  # design height 0 there, same reason
    # and the pantograph does push the wire at its start (the solve saw the contact load):
    # 115 N at 1 m from the anchor lifts the wire by ~4.8 mm (string: 115 N · 1 m / T ≈ 5.7)
    i = int(np.argmin(np.abs(m.x_m - 1.0)))
    lift = q[i, fe.CW_W] - fe.static_design(CP, N_SPANS).q_m[4 * i + fe.CW_W]
    print(f"CW lifted at the pantograph (x = 1 m): {1e3 * lift:.3f} mm")
    assert lift > 3e-3


# -- 3. static elasticity ------------------------------------------------------------------

MID_SPAN_X = 1.5 * L  # mid-span of span 1 (a dropper node)
SUPPORT_X = 2.0 * L  # the middle support of the 4-span line


@pytest.mark.parametrize("x_m", [MID_SPAN_X, SUPPORT_X], ids=["mid_span", "support"])
def test_elasticity_matches_fd_reference(x_m):
    e_ref = cr.elasticity(_ref_dict(CP), N_SPANS, x_m)
    e_fe = float(fe.elasticity_m_per_N(CP, N_SPANS, np.array([x_m]))[0])
    print(f"elasticity at x = {x_m} m: FE {1e3 * e_fe:.4f} mm/N, FD {1e3 * e_ref:.4f} mm/N, "
          f"{100 * (e_fe / e_ref - 1):+.2f} %")  # fmt: skip
    assert 1e-4 < e_ref < 1e-3  # m/N: the reference computes a catenary's elasticity
    # 5 %: the issue's tolerance (measured: -0.3 % mid-span, -1.3 % at the support, from the
    # FE's 1 m elements against the FD dx = 0.05 m)
    assert e_fe == pytest.approx(e_ref, rel=0.05)


ELASTICITY_FORCE_N = 20.0  # small: no dropper slackens (min. design tension ~57 N)


@pytest.mark.parametrize("x_m", [MID_SPAN_X, SUPPORT_X], ids=["mid_span", "support"])
def test_elasticity_through_exudyn_static_solve(static_base, x_m):
    m, q0 = static_base
    _, q1 = _static_solve((x_m, ELASTICITY_FORCE_N))
    i = int(np.argmin(np.abs(m.x_m - x_m)))
    e_exu = (q1[i, fe.CW_W] - q0[i, fe.CW_W]) / ELASTICITY_FORCE_N
    e_ref = cr.elasticity(_ref_dict(CP), N_SPANS, x_m)
    print(f"Exudyn elasticity at x = {x_m} m: {1e3 * e_exu:.4f} mm/N "
          f"({100 * (e_exu / e_ref - 1):+.2f} % vs FD)")  # fmt: skip
    # 5 %: the issue's tolerance, as above; this one goes through the assembled system
    # (matrices, dropper connectors, anchors) rather than fe.elasticity_m_per_N
    assert e_exu == pytest.approx(e_ref, rel=0.05)


# -- 4. wave speed on the contact wire -------------------------------------------------------


def test_pulse_on_contact_wire_travels_at_sqrt_tension_over_mass():
    # the contact wire alone: one 180 m span (no steady arms), no clamp or dropper masses;
    # the CW block of fe.matrices (droppers are connectors, not in K), both ends pinned
    line = 180.0
    cp = dataclasses.replace(CP, span_length_m=line, dropper_positions_m=(60.0, 120.0),
                             contact_wire_clamp_mass_kg=0.0, dropper_mass_kg=0.0)  # fmt: skip
    m = fe.mesh(cp, 1)
    mats = fe.matrices(cp, m)
    nodes = np.arange(len(m.x_m))
    cw = np.sort(np.concatenate([4 * nodes + fe.CW_W, 4 * nodes + fe.CW_T]))
    free = np.setdiff1d(np.arange(len(cw)), [0, len(cw) - 2])  # w at both ends held
    M = mats.M[cw][:, cw][free][:, free].tocsc()
    K = mats.K[cw][:, cw][free][:, free].tocsc()
    x = m.x_m
    x0, width = line / 2, 3.0  # Gaussian pulse, σ = 3 m = 3 elements of the set's mesh
    w0 = np.exp(-0.5 * ((x - x0) / width) ** 2)
    u = np.column_stack([w0, -(x - x0) / width**2 * w0]).ravel()[free]  # heights and slopes
    v = np.zeros_like(u)
    a = spla.spsolve(M, -K @ u)
    dt = 5e-4  # ω dt <= 0.02 for the pulse's wavenumbers: Newmark's period error < 1e-4
    lu = spla.splu((M + 0.25 * dt * dt * K).tocsc())

    def right_peak(u: np.ndarray) -> tuple[float, float]:
        full = np.zeros(len(cw))
        full[free] = u
        w = full[0::2]
        i = np.flatnonzero(x > x0)[np.argmax(w[x > x0])]
        y0, y1, y2 = w[i - 1 : i + 2]
        return x[i] + 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2) * (x[i + 1] - x[i]), w[i]

    seen = {}
    for n in range(1, 801):  # average-acceleration Newmark (no numerical damping)
        a_new = lu.solve(-K @ (u + dt * v + 0.25 * dt * dt * a))
        u, v, a = u + dt * v + 0.25 * dt * dt * (a + a_new), v + 0.5 * dt * (a + a_new), a_new
        if n in (200, 800):  # t = 0.1 s (the two halves apart) and 0.4 s (clear of the end)
            seen[n] = right_peak(u)
    (xa, ha), (xb, hb) = seen[200], seen[800]
    c = (xb - xa) / (600 * dt)
    T, rho = cp.contact_wire_tension_N, cp.contact_wire_mass_kg_per_m
    c0 = np.sqrt(T / rho)
    k = 1.0 / width  # bending raises the group speed by ~ (3/2) EI k²/T
    bending = 1.5 * cp.contact_wire_bending_stiffness_Nm2 * k**2 / T
    print(f"pulse speed {c:.3f} m/s, sqrt(T/rho) {c0:.3f} m/s ({100 * (c / c0 - 1):+.3f} %); "
          f"bending correction for sigma = {width} m: {100 * bending:+.3f} %")  # fmt: skip
    # 2 %: the issue's tolerance; the bending correction (+0.16 %) does not matter at it
    assert c == pytest.approx(c0, rel=0.02)
    # half the pulse goes each way, undistorted (no spurious dispersion or damping): 1 %
    # covers the peak read-off on 1 m nodes
    assert ha == pytest.approx(0.5, rel=0.01) and hb == pytest.approx(0.5, rel=0.01)


# -- 5. bad input ----------------------------------------------------------------------------

REFERENCE_YAML = (PARAMETER_SET_DIR / f"{SET}.yaml").read_text(encoding="utf-8")


def _with_value(key: str, value: str) -> str:
    """The reference YAML with ``key: {value: ...}`` set to ``value`` (YAML text)."""
    pattern = re.compile(rf"^(\s*{key}: \{{value: )(\[[^\]]*\]|[^,]+)(,)", re.M)
    text, n = pattern.subn(lambda mo: mo.group(1) + value + mo.group(3), REFERENCE_YAML)
    assert n == 1, key
    return text


def _load(tmp_path: Path, text: str):
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    return path, load_parameter_set(path)


def test_unmodified_copy_loads(tmp_path):
    _, p = _load(tmp_path, REFERENCE_YAML)  # the edits below are what makes them fail
    assert p.catenary == CP
    _, p = _load(tmp_path, _with_value("presag_m", "0.25"))  # a deep but holdable sag
    assert p.catenary.presag_m == 0.25


DROPS = list(CP.dropper_positions_m)


@pytest.mark.parametrize(
    ("key", "value", "field"),
    [
        ("dropper_positions_m", str([*DROPS[:2], DROPS[1], *DROPS[3:]]), "dropper_positions_m"),
        ("dropper_positions_m", str([*DROPS[:1], DROPS[2], DROPS[1], *DROPS[3:]]),
         "dropper_positions_m"),
        ("dropper_positions_m", str([*DROPS[:-1], L + 1.0]), "dropper_positions_m"),
        ("dropper_positions_m", str([*DROPS[:-1], L]), "dropper_positions_m"),
        ("contact_wire_tension_N", "-20000.0", "contact_wire_tension_N"),
        ("messenger_wire_tension_N", "-16000.0", "messenger_wire_tension_N"),
        ("contact_wire_mass_kg_per_m", "-1.35", "contact_wire_mass_kg_per_m"),
        # deeper than the CW's own sag under its weight (q L²/8T = 0.30 m): droppers would
        # have to push; and deeper than the encumbrance
        ("presag_m", "0.4", "presag_m"),
        ("presag_m", "1.5", "presag_m"),
        # the MW sags (0.6 m) below the CW: negative dropper lengths
        ("encumbrance_m", "0.3", "presag_m"),
        ("element_length_m", str(L / 3), "element_length_m"),
    ],
)  # fmt: skip
def test_bad_fe_input_names_the_field(tmp_path, key, value, field):
    with pytest.raises(InputError) as info:
        _load(tmp_path, _with_value(key, value))
    err = info.value
    assert err.field == f"catenary.{field}"
    assert err.file is not None and err.file.endswith("bad.yaml")
    assert err.allowed
    assert f"catenary.{field}" in str(err)


def test_element_length_the_time_step_cannot_resolve():
    # 300 km/h = 83 m/s: the largest allowed step (1e-3 s) crosses 0.083 m, so a 0.15 m
    # element is crossed in fewer than the 2 steps the contact needs
    short = PARAMS.with_overrides({"catenary.element_length_m": 0.15})
    run = RunConditions(speed_kmh=300.0, n_spans=3, eval_spans=(1, 2), time_step_s=1e-3)
    with pytest.raises(InputError) as info:
        build_model(short, run)
    assert info.value.field == "catenary.element_length_m"
    assert "time_step_s" in str(info.value)
    # the reference element (1 m) passes the same check at the same step
    model = build_model(PARAMS, run)
    model.reset()
