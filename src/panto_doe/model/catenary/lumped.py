"""Lumped catenary (the paper: "two lumped masses m_c, one on each strip"): shape functions along x.

Each strip meets its own catenary mass m_c with one vertical DOF w (absolute height change of
the contact wire above the strip, 0 = undeflected wire height at a pole). The mass hangs on a
spring K_c(x) towards the static height Y(x) with damping C_c, x being the position of the
strip along the line (x = 0 at a pole)::

    m_c(x) w'' + C_c w' + K_c(x) (w − Y(x)) = F_contact

All functions take a math namespace (:mod:`panto_doe.model.forces`) so they give Python,
numpy and Exudyn-symbolic results from one definition. With L = span_length_m,
L_d = dropper_spacing_m, K_0 = mean_stiffness_N_per_m::

    K_c(x) = K_0 [1 + a_s cos(2πx/L) + a_p (p(x) − p̄) + a_d cos(2πx/L_d)]
    p(x)   = cos^(2n)(πx/L)           pole peak, n from the half width w: p(w) = 1/2
    p̄     = mean of p over a span     (so K_0 stays the span mean)
    Y(x)   = −presag sin²(πx/L)       lowest at mid-span (presag > 0)
    y(x)   = A (2/π) asin(cos(πx/L))  zig-zag: triangle wave of period 2L, ±A at the poles
    m_c(x) = m_c [1 + b cos(2πx/L)]   span-periodic mass variation (Kumezawa 1962), b = 0: off

a_s = span_stiffness_variation, a_p = pole_stiffness_peak, a_d = dropper_stiffness_variation,
b = mass_variation, A = zigzag_amplitude_m. Stiffness highest at the poles plus a local peak
(2–3 m wide): the feasibility probe found the peak is what lets the head suspension matter.

References
----------
Seed (Figs. 5–6 show K_c(x) and Y(x) of ST15/15 without numbers); Park, Han & Jang (2003)
and López-García et al. (2007) for the harmonic stiffness form.

Component (``catenary.model: lumped``, :data:`KIND`): :class:`LumpedCatenary` is the parameter
block; :func:`add` gives every contact point its own mass on its own spring (the paper's
"one mass on each strip"), the unilateral penalty contact
(:func:`panto_doe.model.forces.contact_force`) and the stagger; columns
``contact_force_{name}_N`` and ``catenary_w_{name}_m``. The head centre starts at a pole
(x = 0) and travels ``n_spans`` spans.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from panto_doe.model.fields import any_sign, nonneg, positive
from panto_doe.model.forces import (
    PYTHON_MATH,
    MathNamespace,
    contact_force,
    contact_penetration_m,
)
from panto_doe.model.interface import CatenaryKind, ColumnReader, ContactPoint

if TYPE_CHECKING:
    from panto_doe.model.builder import Builder


@dataclass(frozen=True)
class LumpedCatenary:
    """Lumped catenary: one mass above each strip on a spring K_c(x) to rest height Y(x)."""

    mass_kg: float = positive()
    damping_Ns_per_m: float = nonneg()
    span_length_m: float = positive()
    dropper_spacing_m: float = positive()
    mean_stiffness_N_per_m: float = positive()
    span_stiffness_variation: float = any_sign()
    pole_stiffness_peak: float = nonneg()
    pole_peak_half_width_m: float = positive()
    dropper_stiffness_variation: float = any_sign()
    presag_m: float = any_sign()
    zigzag_amplitude_m: float = nonneg()
    contact_stiffness_N_per_m: float = positive()
    contact_smoothing_m: float = positive()
    mass_variation: float = any_sign()


def pole_peak_exponent(span_length_m: float, half_width_m: float) -> float:
    """Exponent n of ``cos^(2n)(πx/L)`` that falls to 1/2 at ``x = half_width_m``."""
    return math.log(0.5) / (2.0 * math.log(math.cos(math.pi * half_width_m / span_length_m)))


@lru_cache(maxsize=64)
def _peak_mean(exponent: float) -> float:
    theta = np.linspace(0.0, np.pi, 20001)
    return float(np.trapezoid((np.cos(theta) ** 2) ** exponent, theta) / np.pi)


def stiffness_N_per_m(m: MathNamespace, x_m: Any, p: Any) -> Any:
    """Catenary stiffness K_c(x) [N/m] at line position ``x_m`` (``p``: Catenary-like)."""
    L = p.span_length_m
    n = pole_peak_exponent(L, p.pole_peak_half_width_m)
    c = m.cos(math.pi * x_m / L)
    peak = m.pow(c * c, n) - _peak_mean(n)
    return p.mean_stiffness_N_per_m * (
        1.0
        + p.span_stiffness_variation * m.cos(2.0 * math.pi * x_m / L)
        + p.pole_stiffness_peak * peak
        + p.dropper_stiffness_variation * m.cos(2.0 * math.pi * x_m / p.dropper_spacing_m)
    )


def rest_height_m(m: MathNamespace, x_m: Any, p: Any) -> Any:
    """Static contact-wire height Y(x) [m] relative to the pole height (presag shape)."""
    s = m.sin(math.pi * x_m / p.span_length_m)
    return -p.presag_m * s * s


def zigzag_m(m: MathNamespace, x_m: Any, p: Any) -> Any:
    """Lateral contact position y(x) [m]: triangle wave of period 2L, ±A at the poles."""
    return p.zigzag_amplitude_m * (2.0 / math.pi) * m.asin(m.cos(math.pi * x_m / p.span_length_m))


def mass_kg(m: MathNamespace, x_m: Any, p: Any) -> Any:
    """Catenary lumped mass m_c(x) [kg] (span-periodic variation, off when mass_variation = 0)."""
    return p.mass_kg * (1.0 + p.mass_variation * m.cos(2.0 * math.pi * x_m / p.span_length_m))


def spring_force_N(m: MathNamespace, x_m: Any, w_m: Any, wdot_m_per_s: Any, p: Any) -> Any:
    """Force [N] of the catenary spring-damper on its mass, positive downwards.

    ``K_c(x) (w − Y(x)) + C_c w'`` with w the wire height change [m], w' its rate [m/s].
    """
    return stiffness_N_per_m(m, x_m, p) * (w_m - rest_height_m(m, x_m, p)) + (
        p.damping_Ns_per_m * wdot_m_per_s
    )


def _catenary_law(cp: Any, speed_m_per_s: float, x0_m: float) -> Any:
    """u = wire height change w; f = K_c(x)(w − Y(x)) + C_c w' at x = v t + x0."""

    def law(m: MathNamespace, t: Any, u: Any, v: Any, offset: Any) -> Any:
        return spring_force_N(m, speed_m_per_s * t + x0_m, u, v, cp)

    return law


def _contact_law(cp: Any) -> Any:
    """u = strip contact-point height − wire height change; penetration = u − offset."""

    def law(m: MathNamespace, t: Any, u: Any, v: Any, offset: Any) -> Any:
        return contact_force(m, u - offset, cp)

    return law


def _add_mass(b: Builder, cp: LumpedCatenary, node: Any, x0_m: float) -> None:
    """Constant mass (Mass1D), or m_c(x(t)) through a mass-matrix user function when varied."""
    if cp.mass_variation == 0.0:
        b.mbs.AddObject(b.ii.ObjectMass1D(nodeNumber=node, mass=cp.mass_kg))
        return
    speed = b.run.speed_m_per_s

    def mass_matrix(mbs: Any, t: float, item: Any, q: Any, q_t: Any) -> np.ndarray:
        return np.array([[mass_kg(PYTHON_MATH, speed * t + x0_m, cp)]])

    b.keep_alive.append(mass_matrix)
    b.mbs.AddObject(
        b.ii.ObjectGenericODE2(
            nodeNumbers=[node],
            massMatrix=np.array([[cp.mass_kg]]),
            massMatrixUserFunction=mass_matrix,
        )
    )


def _add_contact(b: Builder, cp: LumpedCatenary, c: ContactPoint) -> None:
    """The catenary mass of one contact point, its spring, the contact and the stagger."""
    x0 = c.x0_m
    K0 = float(stiffness_N_per_m(PYTHON_MATH, x0, cp))
    w0 = float(rest_height_m(PYTHON_MATH, x0, cp)) + c.static_force_N / K0
    wire_height_ref = c.position[2] - contact_penetration_m(cp, c.static_force_N) - w0
    node = b.mbs.AddNode(b.ii.Node1D(referenceCoordinates=[0.0], initialCoordinates=[w0]))
    _add_mass(b, cp, node, x0)
    w_marker = b.mbs.AddMarker(b.ii.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    linear = b.backend == "linear"
    spring = b.coordinate_connector(
        [b.ground_coordinate, w_marker],
        _catenary_law(cp, b.run.speed_m_per_s, x0),
        stiffness=K0 if linear else 0.0,
        damping=cp.damping_Ns_per_m if linear else 0.0,
        offset=float(rest_height_m(PYTHON_MATH, x0, cp)) if linear else 0.0,
    )
    y0 = float(zigzag_m(PYTHON_MATH, x0, cp))
    if c.set_lateral is not None:
        c.set_lateral(y0)
    contact = b.coordinate_connector(
        [w_marker, c.marker],
        _contact_law(cp),
        stiffness=cp.contact_stiffness_N_per_m if linear else 0.0,
        damping=0.0,
        offset=wire_height_ref + (cp.contact_smoothing_m if linear else 0.0),
    )
    b.sensor_object(f"{c.name}_contact_force", contact, "Force")
    b.sensor_node(f"{c.name}_catenary_w", node)
    b.drawing["contacts"].append(
        {
            "strip": c.name,
            "wire_height_ref_m": wire_height_ref,
            "x_m": c.position[0],
            "y_m": y0,
            "w0_m": w0,
        }
    )
    speed, mbs, set_lateral = b.run.speed_m_per_s, b.mbs, c.set_lateral
    if set_lateral is not None:
        b.prestep_actions.append(lambda t: set_lateral(zigzag_m(PYTHON_MATH, speed * t + x0, cp)))
    if linear:

        def update_catenary(t: float) -> None:
            x = speed * t + x0
            mbs.SetObjectParameter(
                spring, "stiffness", float(stiffness_N_per_m(PYTHON_MATH, x, cp))
            )
            mbs.SetObjectParameter(spring, "offset", float(rest_height_m(PYTHON_MATH, x, cp)))

        b.prestep_actions.append(update_catenary)


def add(b: Builder, cp: LumpedCatenary, contacts: list[ContactPoint]) -> ColumnReader:
    """Add one catenary mass per contact point; return the reader of the columns."""
    for c in contacts:
        _add_contact(b, cp, c)
    names = [c.name for c in contacts]

    def columns(series: Any) -> dict[str, np.ndarray]:
        out = {"time_s": series(f"{names[0]}_contact_force")[:, 0]}
        out.update({f"contact_force_{n}_N": series(f"{n}_contact_force")[:, 1] for n in names})
        out.update({f"catenary_w_{n}_m": series(f"{n}_catenary_w")[:, 1] for n in names})
        return out

    return columns


KIND = CatenaryKind(
    name="lumped",
    parameters=LumpedCatenary,
    check=lambda cp: [],
    start_position_m=lambda cp, behind_m: 0.0,
    travel_m=lambda cp, n_spans, behind_m: n_spans * cp.span_length_m,
    add=add,
    tail_after_window_m=lambda cp: 0.0,  # raw statistics of the window: nothing read after it
)
