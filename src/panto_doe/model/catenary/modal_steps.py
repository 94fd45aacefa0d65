"""Compiled per-step kernel of the reduced FE line (:mod:`.fe_modal`): the modes over one step.

The modal oscillators η̈ + c η̇ + ω² η = f(t) are advanced exactly over a step h for a
generalised force f linear in time between the step's ends (first-order hold):
``η₁ = P₁₁ η₀ + P₁₂ η̇₀ + A₀ f₀ + A₁ f₁`` and ``η̇₁ = P₂₁ η₀ + P₂₂ η̇₀ + B₀ f₀ + B₁ f₁``, the
coefficients one per mode (:func:`panto_doe.model.catenary.fe_modal.step_coefficients`).
One call per solver step (:func:`advance`) completes the step Exudyn has just solved and
predicts, for the next, the free contact-wire height under each contact point and the
compliance the contact sees there. Everything here touches full-length (modal) vectors;
none of it runs in Python.

Array layout (one array per role keeps the call's dispatch short):

- ``modal`` (3 × modes): η, η̇ and the generalised force f at the last completed step;
- ``coef`` (8 × modes): P₁₁, P₁₂, P₂₁, P₂₂, A₀, A₁, B₀, B₁;
- ``drops`` (droppers × modes): each dropper's stretch per unit modal amplitude;
- ``dropper`` (3 × droppers): rest stretch s₀, force at the last step, stretch;
- ``law``: dropper stiffness, its damping given back, the ramp's half-width, the
  fixed-point tolerance [N];
- ``contacts`` (contacts × :data:`CONTACT_FIELDS`), ``shapes`` (2 × contacts × modes: at
  the last completed step, at the end of the next).
"""

from __future__ import annotations

import numba
import numpy as np

#: Fixed-point passes on the dropper forces of a step, at most.
MAX_ITERATIONS = 20
#: Droppers stretched by less than this many ramp half-widths (0.1 mm, 10 N at 100 kN/m)
#: after a step's first pass are iterated on; the others' stretch moves by far less than
#: that in the passes (a dropper's one-step compliance times the force changes).
TAUT_MARGIN = 10.0
#: Columns of the ``contacts`` array: position at the next step's end [m], element there,
#: force at the last completed step [N], force at the step just solved [N], the free CW
#: height at the next step's end [m] (static design included), the compliance there [m/N]
#: (modes over one step plus residual).
CONTACT_FIELDS = 6
X_NEXT, ELEMENT, FORCE_OLD, FORCE_NEW, HEIGHT, COMPLIANCE = range(CONTACT_FIELDS)


@numba.njit(cache=True)
def smooth_ramp(x: float, w: float) -> float:
    """The full line's dropper law (:func:`panto_doe.model.forces.smooth_ramp`) on a float:
    0 below −w, (x + w)²/(4w) on [−w, w], x above w (a test holds the two equal)."""
    if x > w:
        return x
    if x < -w:
        return 0.0
    return (x + w) * (x + w) / (4.0 * w)


@numba.njit(cache=True)
def hermite(xi: float, le: float) -> tuple[float, float, float, float]:
    """:func:`panto_doe.model.catenary.fe.hermite` (w0, θ0, w1, θ1) as a tuple (a test holds
    the two equal)."""
    return (
        1.0 - 3.0 * xi**2 + 2.0 * xi**3,
        le * (xi - 2.0 * xi**2 + xi**3),
        3.0 * xi**2 - 2.0 * xi**3,
        le * (-(xi**2) + xi**3),
    )


@numba.njit(cache=True, fastmath=True)
def _dot(a: np.ndarray, b: np.ndarray) -> float:
    total = 0.0
    for i in range(a.size):
        total += a[i] * b[i]
    return total


@numba.njit(cache=True, fastmath=True)
def _axpy(alpha: float, x: np.ndarray, y: np.ndarray) -> None:
    for i in range(x.size):
        y[i] += alpha * x[i]


@numba.njit(cache=True, fastmath=True)
def _place(
    contacts: np.ndarray,
    shapes: np.ndarray,
    mesh_x: np.ndarray,
    cw_shapes: np.ndarray,
    cw_static: np.ndarray,
    residual: np.ndarray,
) -> None:
    """Each contact point at its next position: element, mode shapes φ(x), static height and
    residual flexibility Nᵀ R N there (the element's Hermite weights N)."""
    for c in range(contacts.shape[0]):
        x, e = contacts[c, X_NEXT], int(contacts[c, ELEMENT])
        while e < mesh_x.size - 2 and x >= mesh_x[e + 1]:  # the contact only moves forward
            e += 1
        le = mesh_x[e + 1] - mesh_x[e]
        n = hermite((x - mesh_x[e]) / le, le)
        contacts[c, ELEMENT] = e
        row, a, b = shapes[1, c], cw_shapes[e], cw_shapes[e + 1]
        for i in range(row.size):
            row[i] = n[0] * a[0, i] + n[1] * a[1, i] + n[2] * b[0, i] + n[3] * b[1, i]
        static = n[0] * cw_static[e, 0] + n[1] * cw_static[e, 1]
        contacts[c, HEIGHT] = static + n[2] * cw_static[e + 1, 0] + n[3] * cw_static[e + 1, 1]
        g = 0.0
        for r in range(4):
            for k in range(4):
                g += n[r] * residual[e, r, k] * n[k]
        contacts[c, COMPLIANCE] = g


@numba.njit(cache=True, fastmath=True)
def _dropper(
    j: int, modal: np.ndarray, drops: np.ndarray, dropper: np.ndarray, law: np.ndarray
) -> float:
    """Dropper ``j``'s stretch (into ``dropper[2]``) and the force the linear modes lack: the
    slack part of its spring taken back, the Rayleigh stiffness damping given back."""
    k, damping, w = law[0], law[1], law[2]
    q, v, row = modal[0], modal[1], drops[j]
    s, sd = 0.0, 0.0
    for i in range(q.size):
        s += row[i] * q[i]
        sd += row[i] * v[i]
    s += dropper[0, j]
    dropper[2, j] = s
    return damping * sd - k * (smooth_ramp(s, w) - s)


@numba.njit(cache=True, fastmath=True)
def _hand_over(
    rows: np.ndarray,
    modal: np.ndarray,
    coef: np.ndarray,
    drops: np.ndarray,
    dropper: np.ndarray,
    law: np.ndarray,
    f1: np.ndarray,
    g: np.ndarray,
) -> int:
    """Hand the modes the force change of each dropper in ``rows`` that has changed by more
    than the tolerance since it last was (a smaller change waits until it grows past it);
    the number handed over."""
    q, v = modal[0], modal[1]
    g[:] = 0.0
    changed = 0
    for j in rows:
        force = _dropper(j, modal, drops, dropper, law)
        delta = force - dropper[1, j]
        if abs(delta) > law[3]:
            _axpy(delta, drops[j], g)
            dropper[1, j] = force
            changed += 1
    if changed:
        for i in range(q.size):
            f1[i] += g[i]
            q[i] += coef[5, i] * g[i]
            v[i] += coef[7, i] * g[i]
    return changed


@numba.njit(cache=True)
def _complete(
    modal: np.ndarray,
    coef: np.ndarray,
    drops: np.ndarray,
    dropper: np.ndarray,
    law: np.ndarray,
    contacts: np.ndarray,
    shapes: np.ndarray,
) -> None:
    """Advance the modes over the step just solved (its end forces ``contacts[:, FORCE_NEW]``
    at ``shapes[1]``), then the dropper forces at its end: every dropper once, then by
    fixed-point iteration those near slack (within :data:`TAUT_MARGIN` ramp half-widths;
    a dropper's one-step compliance times its stiffness is ≪ 1, so it converges)."""
    q, v, f0 = modal[0], modal[1], modal[2]
    f1 = f0.copy()
    for c in range(contacts.shape[0]):
        _axpy(contacts[c, FORCE_NEW], shapes[1, c], f1)
        _axpy(-contacts[c, FORCE_OLD], shapes[0, c], f1)
    for i in range(q.size):
        qi, vi = q[i], v[i]
        q[i] = coef[0, i] * qi + coef[1, i] * vi + coef[4, i] * f0[i] + coef[5, i] * f1[i]
        v[i] = coef[2, i] * qi + coef[3, i] * vi + coef[6, i] * f0[i] + coef[7, i] * f1[i]
    g = np.empty(q.size)
    _hand_over(np.arange(drops.shape[0]), modal, coef, drops, dropper, law, f1, g)
    near = np.flatnonzero(dropper[2] < TAUT_MARGIN * law[2])
    for _ in range(MAX_ITERATIONS):
        if near.size == 0 or _hand_over(near, modal, coef, drops, dropper, law, f1, g) == 0:
            break
    f0[:] = f1
    shapes[0] = shapes[1]
    contacts[:, FORCE_OLD] = contacts[:, FORCE_NEW]


@numba.njit(cache=True)
def advance(
    complete: bool,
    modal: np.ndarray,
    coef: np.ndarray,
    drops: np.ndarray,
    dropper: np.ndarray,
    law: np.ndarray,
    contacts: np.ndarray,
    shapes: np.ndarray,
    mesh: tuple[np.ndarray, ...],
    record: np.ndarray,
) -> None:
    """One solver step of the modes.

    ``complete``: the modes are advanced over the step Exudyn has just solved and its end
    recorded (``record``: the support rows' CW heights; its last entry, the slack count, is
    the caller's). Then the contact points move to ``contacts[:, X_NEXT]``
    and get, for the step ahead, their free CW height (the contact forces falling to zero
    at the step's end) and their compliance: the modes' displacement per newton of
    step-end force, Σ φ² A₁, plus the residual flexibility. ``mesh``: (node positions,
    CW shapes per node, CW static design per node, residual per element, support rows).
    """
    mesh_x, cw_shapes, cw_static, residual, supports = mesh
    if complete:
        _complete(modal, coef, drops, dropper, law, contacts, shapes)
        for r in range(supports.shape[0]):
            record[r] = _dot(supports[r], modal[0])
    _place(contacts, shapes, mesh_x, cw_shapes, cw_static, residual)
    _predict(modal, coef, contacts, shapes)


@numba.njit(cache=True, fastmath=True)
def _predict(modal: np.ndarray, coef: np.ndarray, contacts: np.ndarray, shapes: np.ndarray) -> None:
    """Add the modes' free height and one-step compliance at the contact points (their
    static height and residual flexibility already placed): the step ahead with the
    droppers' force held and the contact forces falling to zero at its end."""
    q, v, f0 = modal[0], modal[1], modal[2]
    for c in range(contacts.shape[0]):
        phi = shapes[1, c]
        w, g = 0.0, 0.0
        for i in range(q.size):
            contact = 0.0
            for cc in range(contacts.shape[0]):
                contact += contacts[cc, FORCE_OLD] * shapes[0, cc, i]
            free = coef[0, i] * q[i] + coef[1, i] * v[i] + coef[4, i] * f0[i]
            w += phi[i] * (free + coef[5, i] * (f0[i] - contact))
            g += phi[i] * phi[i] * coef[5, i]
        contacts[c, HEIGHT] += w
        contacts[c, COMPLIANCE] += g
