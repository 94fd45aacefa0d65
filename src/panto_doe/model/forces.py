"""Force laws of the pantograph–catenary model, each written once against a math namespace.

Every law takes a *math namespace* ``m`` as its first argument and uses only
``m.where, m.tanh, m.abs, m.sqrt, m.cos, m.sin, m.pow, m.asin, m.const`` on its arguments, never
Python ``if``, ``max``, ``abs`` or ``math.*``. The same code therefore yields

- a plain Python function (``PYTHON_MATH``, scalar floats, used as an Exudyn Python user
  function and by the scipy reference),
- a vectorised numpy function (``NUMPY_MATH``, arrays of any shape, used by the
  discrepancy rig model, plots and tests),
- an Exudyn symbolic expression (``symbolic_math()``, recorded by
  ``exudyn.advancedUtilities.CreateSymbolicUserFunction``; a Python ``if`` or ``math.tanh``
  on a symbolic value would be evaluated once at recording time and frozen silently;
  tests/model/test_forces.py runs both backends on the same model).

Head-suspension law (Larsson & Drugge, Fig. 4 and text; extensions are off at 0)
-------------------------------------------------------------------------------------
``suspension_force(m, z, zdot, p)`` with compression ``z`` [m] counted from the preloaded
top position (z = 0 at the top stop, z > 0 compressed), ``zdot = dz/dt`` [m/s] and ``p``
any object with the attributes of :class:`panto_doe.model.suspension.HeadSuspension`
returns the force [N] the suspension exerts on the strip, positive upwards::

    F = P + K z + (K_B - K) r_e(z - S)                   preload, piecewise-linear spring
        + k3 z^3                                         progressive stiffness (0 = off)
        + C zdot + c2 zdot |zdot|                        viscous, quadratic damping (0 = off)
        + F_f tanh(zdot / v_reg)                         regularised Coulomb friction
        - K_top r_e(-z - e)                              stiff top stop for z < 0

with P = preload_N, K = stiffness_N_per_m, K_B = end_stop_stiffness_N_per_m,
S = end_stop_distance_m, C = viscous_damping_Ns_per_m, F_f = friction_N,
v_reg = friction_regularisation_velocity_m_per_s, e = end_stop_smoothing_m,
K_top = top_stop_stiffness_N_per_m, k3 = progressive_stiffness_N_per_m3,
c2 = quadratic_damping_Ns2_per_m2.

``r_e`` is :func:`smooth_ramp`, a C¹ ramp that equals ``max(x, 0)`` outside ``|x| <= e``
and is a parabola inside: the end-stop kink is rounded over ±e (an unrounded kink made the
Newton solver hang, data/model_assumptions.md), and the top stop starts exactly at z = 0 because its
ramp is shifted by e. Coulomb friction F_f sign(zdot) is regularised as F_f tanh(zdot/v_reg):
at |zdot| = 2 v_reg it reaches 96 % of F_f; results converge as v_reg → 0
(tests/model/test_convergence.py halves v_reg and compares F_m and σ).

Example (numpy, as the discrepancy rig and the scipy reference use it)::

    import numpy as np
    from panto_doe.model.forces import NUMPY_MATH, suspension_force
    from panto_doe.model.parameters import load_parameter_set
    hs = load_parameter_set("larsson_drugge_table1").head_suspension
    z = np.linspace(-0.001, 0.05, 200)
    force_N = suspension_force(NUMPY_MATH, z, np.zeros_like(z), hs)

References
----------
T. Larsson, L. Drugge, "Dynamic behaviour of pantographs due to different wear situations"
Luleå University of Technology, Fig. 4 and Table 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from panto_doe.model.exudyn_loader import load_exudyn
from panto_doe.model.roots import find_root


class MathNamespace(Protocol):
    """Operations a force law may use on its (scalar, array or symbolic) arguments."""

    def where(self, condition: Any, if_true: Any, if_false: Any) -> Any:
        """Elementwise ``if_true if condition else if_false``."""

    def const(self, value: float) -> Any:
        """Wrap a Python float in the namespace's number type."""

    def tanh(self, x: Any) -> Any: ...
    def abs(self, x: Any) -> Any: ...
    def sqrt(self, x: Any) -> Any: ...
    def cos(self, x: Any) -> Any: ...
    def sin(self, x: Any) -> Any: ...
    def pow(self, x: Any, exponent: float) -> Any: ...
    def asin(self, x: Any) -> Any: ...


@dataclass(frozen=True)
class _PythonMath:
    """Scalar Python floats (Exudyn Python user functions, scipy right-hand sides)."""

    name: str = "python"

    def where(self, condition: Any, if_true: Any, if_false: Any) -> Any:
        return if_true if condition else if_false

    def const(self, value: float) -> float:
        return float(value)

    def tanh(self, x: float) -> float:
        return math.tanh(x)

    def abs(self, x: float) -> float:
        return math.fabs(x)

    def sqrt(self, x: float) -> float:
        return math.sqrt(x)

    def cos(self, x: float) -> float:
        return math.cos(x)

    def sin(self, x: float) -> float:
        return math.sin(x)

    def pow(self, x: float, exponent: float) -> float:
        return math.pow(x, exponent)

    def asin(self, x: float) -> float:
        return math.asin(x)


@dataclass(frozen=True)
class _NumpyMath:
    """Vectorised numpy arrays (rig model, plots, tests)."""

    name: str = "numpy"

    def where(self, condition: Any, if_true: Any, if_false: Any) -> np.ndarray:
        return np.where(condition, if_true, if_false)

    def const(self, value: float) -> float:
        return float(value)

    def tanh(self, x: Any) -> np.ndarray:
        return np.tanh(x)

    def abs(self, x: Any) -> np.ndarray:
        return np.abs(x)

    def sqrt(self, x: Any) -> np.ndarray:
        return np.sqrt(x)

    def cos(self, x: Any) -> np.ndarray:
        return np.cos(x)

    def sin(self, x: Any) -> np.ndarray:
        return np.sin(x)

    def pow(self, x: Any, exponent: float) -> np.ndarray:
        return np.power(x, exponent)

    def asin(self, x: Any) -> np.ndarray:
        return np.arcsin(x)


class _SymbolicMath:
    """Exudyn symbolic expressions (``exudyn.symbolic``), for symbolic user functions."""

    name = "symbolic"

    def __init__(self) -> None:
        self._s = load_exudyn().symbolic

    def _real(self, x: Any) -> Any:
        return x if isinstance(x, self._s.Real) else self._s.Real(float(x))

    def where(self, condition: Any, if_true: Any, if_false: Any) -> Any:
        return self._s.IfThenElse(self._real(condition), self._real(if_true), self._real(if_false))

    def const(self, value: float) -> Any:
        return self._s.Real(float(value))

    def tanh(self, x: Any) -> Any:
        return self._s.tanh(self._real(x))

    def abs(self, x: Any) -> Any:
        return self._s.abs(self._real(x))

    def sqrt(self, x: Any) -> Any:
        return self._s.sqrt(self._real(x))

    def cos(self, x: Any) -> Any:
        return self._s.cos(self._real(x))

    def sin(self, x: Any) -> Any:
        return self._s.sin(self._real(x))

    def pow(self, x: Any, exponent: float) -> Any:
        return self._s.pow(self._real(x), self._real(exponent))

    def asin(self, x: Any) -> Any:
        return self._s.asin(self._real(x))


PYTHON_MATH: MathNamespace = _PythonMath()
NUMPY_MATH: MathNamespace = _NumpyMath()
_SYMBOLIC_MATH: list[_SymbolicMath] = []


def symbolic_math() -> MathNamespace:
    """Return the Exudyn symbolic namespace (imports exudyn on first use)."""
    if not _SYMBOLIC_MATH:
        _SYMBOLIC_MATH.append(_SymbolicMath())
    return _SYMBOLIC_MATH[0]


def math_namespace(backend: str) -> MathNamespace:
    """Namespace for a user-function backend: ``"python"``, ``"numpy"`` or ``"symbolic"``."""
    if backend == "python":
        return PYTHON_MATH
    if backend == "numpy":
        return NUMPY_MATH
    if backend == "symbolic":
        return symbolic_math()
    raise ValueError(f"unknown math backend {backend!r} (allowed: python, numpy, symbolic)")


def smooth_ramp(m: MathNamespace, x: Any, half_width: float) -> Any:
    """C¹ ramp: 0 for x < −w, (x + w)²/(4w) for |x| ≤ w, x for x > w (w = half_width > 0)."""
    w = float(half_width)
    inner = (x + w) * (x + w) / (4.0 * w)
    return m.where(x > w, x, m.where(x < -w, m.const(0.0), inner))


def onset_ramp(m: MathNamespace, x: Any, half_width: float) -> Any:
    """C¹ ramp that is exactly 0 for x ≤ 0 and x − w for x ≥ 2w (unilateral contacts/stops)."""
    return smooth_ramp(m, x - float(half_width), half_width)


def suspension_force(m: MathNamespace, z: Any, zdot: Any, p: Any) -> Any:
    """Head-suspension force on the strip [N], positive upwards (law in the module docstring).

    Parameters
    ----------
    m : MathNamespace
        ``PYTHON_MATH``, ``NUMPY_MATH`` or ``symbolic_math()``.
    z : float | ndarray | symbolic
        Compression from the preloaded top position [m] (0 at the top stop, > 0 compressed).
    zdot : float | ndarray | symbolic
        Compression velocity [m/s].
    p : HeadSuspension-like
        Object with the ``head_suspension.*`` attributes (see module docstring).
    """
    e = p.end_stop_smoothing_m
    spring = (
        p.preload_N
        + p.stiffness_N_per_m * z
        + (p.end_stop_stiffness_N_per_m - p.stiffness_N_per_m)
        * smooth_ramp(m, z - p.end_stop_distance_m, e)
    )
    if p.progressive_stiffness_N_per_m3 != 0.0:  # parameter, not a state: safe to branch
        spring = spring + p.progressive_stiffness_N_per_m3 * z * z * z
    top_stop = p.top_stop_stiffness_N_per_m * onset_ramp(m, -z, e)
    damping = p.viscous_damping_Ns_per_m * zdot + p.friction_N * m.tanh(
        zdot / p.friction_regularisation_velocity_m_per_s
    )
    if p.quadratic_damping_Ns2_per_m2 != 0.0:
        damping = damping + p.quadratic_damping_Ns2_per_m2 * zdot * m.abs(zdot)
    return spring + damping - top_stop


def frame_force(m: MathNamespace, zdot: Any, p: Any) -> Any:
    """Frame damping force [N] resisting the head-pivot vertical velocity ``zdot`` [m/s].

    ``C_F zdot + F_frame tanh(zdot / v_reg)`` with ``p`` a Frame-like object
    (``frame_damping_Ns_per_m``, ``friction_N``, ``friction_regularisation_velocity_m_per_s``);
    the paper (Table 1) models C_F as a linear viscous damper, frame friction is off at 0.
    """
    force = p.frame_damping_Ns_per_m * zdot
    if p.friction_N != 0.0:
        force = force + p.friction_N * m.tanh(zdot / p.friction_regularisation_velocity_m_per_s)
    return force


def contact_force(m: MathNamespace, penetration: Any, p: Any) -> Any:
    """Unilateral penalty contact force [N] (≥ 0, exactly 0 when ``penetration`` ≤ 0).

    ``k_c r(penetration)`` with ``k_c = contact_stiffness_N_per_m`` and the onset ramp of
    half-width ``contact_smoothing_m`` (``p`` a Catenary-like object); contact is lost as soon
    as the strip separates from the wire, so the loss share is the time share with force 0.
    """
    return p.contact_stiffness_N_per_m * onset_ramp(m, penetration, p.contact_smoothing_m)


def contact_penetration_m(p: Any, force_N: float) -> float:
    """Penetration [m] at which the penalty contact of ``p`` carries ``force_N`` (static)."""

    def residual(d: float) -> float:
        return float(contact_force(NUMPY_MATH, d, p)) - force_N

    return find_root(residual, 0.0, 1.0, xtol=1e-15)
