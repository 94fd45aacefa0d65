"""What the reduced FE line solves once and shares: the static design's key and the kept modes.

A fit of a line test runs the line once per evaluation; a change of the damping or the
contact law must re-solve nothing (:func:`fe.design_key`), a change of the mass or the
stiffness must re-solve the modes, and the every-mode shortcut of :func:`fe_modal.kept_modes`
must give the modes the Ritz step gives.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from panto_doe.model import load_parameter_set
from panto_doe.model.catenary import fe, fe_modal

CP = load_parameter_set("en50318_2002_reference").with_catenary_kind("fe_modal").catenary


def _changed(cp: fe.FECatenary, name: str) -> fe.FECatenary:
    """``cp`` with one field moved by 10 % (a zero one to 0.1, the dropper positions by 0.1 m)."""
    value = getattr(cp, name)
    if isinstance(value, tuple):
        return dataclasses.replace(cp, **{name: tuple(x + 0.1 for x in value)})
    return dataclasses.replace(cp, **{name: 1.1 * value if value else 0.1})


def _design_arrays(cp: fe.FECatenary) -> list[np.ndarray]:
    """Everything of a two-span line (one interior support) the modes are solved from."""
    d = fe.static_design(cp, 2)
    K = fe.taut_stiffness(cp, d.mesh, d.matrices.K)
    return [d.mesh.x_m, d.q_m, d.dropper_force_N, d.dropper_unstretched_m, d.preload_N,
            d.matrices.M.toarray(), K.toarray()]  # fmt: skip


@pytest.mark.parametrize("name", [f.name for f in dataclasses.fields(fe.FECatenary)])
def test_design_key_leaves_out_exactly_the_fields_the_design_does_not_use(name):
    before, after = _design_arrays(CP), _design_arrays(_changed(CP, name))
    same = all(
        a.shape == b.shape and np.array_equal(a, b) for a, b in zip(before, after, strict=True)
    )
    assert same == (name in fe.OUTSIDE_DESIGN)
    assert (fe.design_key(_changed(CP, name)) == fe.design_key(CP)) == same


def test_a_damping_change_reuses_the_modes_and_a_mass_change_does_not():
    line = fe_modal.modal_line(CP, 1, 100.0)
    damped = dataclasses.replace(CP, rayleigh_mass_coefficient_per_s=0.3)
    assert fe_modal.modal_line(damped, 1, 100.0) is line
    heavier = _changed(CP, "contact_wire_mass_kg_per_m")
    assert fe_modal.modal_line(heavier, 1, 100.0).omega_rad_per_s[0] < line.omega_rad_per_s[0]


def test_every_mode_when_the_kept_modes_and_dropper_shapes_span_the_line():
    design, K, M, position, w2, every_mode = fe_modal._taut_line(fe.design_key(CP), 1)
    n, nd = len(w2), len(design.dropper_nodes)
    # a cut-off in the first gap between modes that keeps at least n − nd of them: j modes
    j = next(j for j in range(n - nd, n) if w2[j - 1] < w2[j])
    top_hz = 0.5 * (np.sqrt(w2[j - 1]) + np.sqrt(w2[j])) / (2 * np.pi)
    assert fe_modal.kept_modes(w2, top_hz, nd) == n
    assert fe_modal.kept_modes(w2, top_hz, n - j - 1) == j  # one dropper shape too few
    nodes = 4 * design.dropper_nodes
    omega, _ = fe_modal._with_dropper_shapes(
        K, M, every_mode[:, :j], position[nodes + fe.CW_W], position[nodes + fe.MW_W]
    )
    # the Ritz step on a basis that spans every coordinate: the line's own modes, up to the
    # round-off of two dense eigensolvers (1e-9 of each ω)
    np.testing.assert_allclose(omega, np.sqrt(w2), rtol=1e-9)
    line = fe_modal.modal_line(CP, 1, top_hz)
    np.testing.assert_array_equal(line.omega_rad_per_s, np.sqrt(w2))
