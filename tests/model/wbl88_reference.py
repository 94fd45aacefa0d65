"""Independent model of the full WBL88 pantograph under a prescribed contact-wire motion.

Written for the tests of ``panto_doe`` separately from ``model/pantograph/wbl88.py`` and
``model/pantograph/wbl88_geometry.py`` (the Exudyn builder and its frame geometry): it
imports nothing of ``panto_doe`` and reads only the parameter set's values (any object with
the ``frame``, ``head``, ``head_suspension`` and ``catenary`` attributes of a
``Parameters``). The
equations are derived here, in reduced coordinates, and integrated with scipy's DOP853
(the Exudyn model integrates index-3 constrained equations with generalized-α).

System (x running direction, y lateral, z up; base hinge A at the origin):

* **Frame** — one degree of freedom, the lower-arm angle θ1. The lower arm A–B, the upper
  arm B–E with its extension D, the coupling rod A2–D and the levelling link G–H are planar
  (x–z); the closed loops are solved in closed form at every θ1 as intersections of two
  circles (D: radius d about B and ℓ_rod about A2; H: radius h about E and ℓ_link about G),
  which gives the upper-arm angle θ2(θ1) and the head pitch φ(θ1). The design rules of the
  working configuration are re-derived here in closed form (:func:`design`): θ1 at the
  working angle; θ2 with the head pivot E above A; A2 = (a, z_A2) with a such that E moves
  vertically (dx_E/dθ1 = 0) — A2 lies on the normal through D to D's velocity; G = f B with
  f such that the head pitch is stationary (dφ/dθ1 = 0), linear in f because B ⊥ dB/dθ1.
* **Head** — rigid body at E, pitching with φ(θ1); mass and pitch inertia from the set.
* **Strips** — two rigid bodies, each sliding along the head's z (ζ, from the static
  compression) and rolling about the head's x (ρ): q = (θ1, ζ_front, ρ_front, ζ_rear,
  ρ_rear), five degrees of freedom in all.
* **Inertias** — the arms, rod and link are uniform bars of 0.05 m section (pitch inertia
  m (L² + t²)/12 about their midpoint, where their mass is); a strip is a 0.04 × strip
  length × 0.04 m box; the head's inertias are the set's. These shapes are the model's
  (its bodies' drawn extents), stated here since the parameter set gives masses only.
* **Forces** — gravity on the head and the strips (the arms' weight is balanced by the
  raising device and left out, as the model states); the uplift (static + aerodynamic
  0.00105 v² + the weight of head and strips) as a constant vertical force at E; the frame
  damper C_F on the stroke of the lower-arm point at ``damper_lever_arm_m`` from A along
  that point's tangent at the working angle (generalized force −C_F r² cos²(θ1 − θ1₀) θ̇1);
  two head suspensions per strip at ±``suspension_lateral_offset_m``, each with the
  piecewise-linear law of the paper's Fig. 4 as the parameter set documents it (preload,
  stiffness, end stop rounded over ±e, top stop, viscous damping, tanh-regularised friction)
  written here again; a unilateral penalty contact of stiffness k_c with a C¹ onset over
  2 e_c at the contact point, which slides laterally with the zig-zag.
* **Equations** — Kane's form: M(q) q̈ = Q(q, q̇, t) − h(q, q̇), with the partial
  velocities of every body (frame bodies: derivatives in θ1 by central differences of the
  closed-form configuration, step 1e-4 rad, truncation ≈ 1e-9 relative) and the
  velocity-product terms (centripetal, Coriolis, gyroscopic of the rolling strips).

Drive: the contact-wire height above each strip is prescribed, w(t) = Y(x) + F₀/K_c(x) at
x = v t + x₀ — the lumped line's quasi-static shape under the static contact force F₀ (its
stiffness K_c(x) with the pole peak, presag Y(x), from the formulas of the lumped catenary's
documentation, written here again) — so the pantograph meets the stiff poles and the
droppers' stiffness ripple without a catenary model of its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

G_M_PER_S2 = 9.81
BAR_SECTION_M = 0.05  # arms, rod, link: uniform bars of this section (see module doc)
STRIP_SECTION_M = 0.04  # strip: a box of this section along x and z
#: the frame's configuration is interpolated in θ1 (Chebyshev, CHEB_POINTS nodes) on
#: θ1₀ ± THETA1_RANGE_RAD (the head moves a few cm: |Δθ1| < 0.05 rad); the interpolant and
#: its two derivatives match the closed form to ~1e-12 (tests/model/test_wbl88_reference.py)
THETA1_RANGE_RAD = 0.15
CHEB_POINTS = 32


@dataclass(frozen=True)
class Design:
    """Working configuration of the frame, derived from the design rules (x, z) [m]."""

    theta1_rad: float
    theta2_rad: float
    A2: tuple[float, float]
    rod_m: float
    link_m: float
    link_fraction: float
    B: tuple[float, float]
    D: tuple[float, float]
    E: tuple[float, float]
    G: tuple[float, float]
    H: tuple[float, float]


def design(fr: Any) -> Design:
    """Closed-form working geometry of the frame (design rules in the module doc)."""
    L1, L2, d = fr.lower_arm_length_m, fr.upper_arm_length_m, fr.upper_arm_extension_m
    t1 = math.radians(fr.lower_arm_working_angle_deg)
    c1, s1 = math.cos(t1), math.sin(t1)
    t2 = math.acos(L1 * c1 / L2)  # x_E = L1 cos θ1 − L2 cos θ2 = 0, E above the elbow
    c2, s2 = math.cos(t2), math.sin(t2)
    B = (L1 * c1, L1 * s1)
    E = (0.0, B[1] + L2 * s2)
    D = (B[0] + d * c2, B[1] - d * s2)
    dt2 = L1 * s1 / (L2 * s2)  # dθ2/dθ1 that keeps dx_E/dθ1 = L2 sin θ2 θ2' − L1 sin θ1 = 0
    dD = (-L1 * s1 - d * s2 * dt2, L1 * c1 - d * c2 * dt2)
    z_a2 = fr.coupling_rod_base_z_m
    a2x = D[0] + (D[1] - z_a2) * dD[1] / dD[0]  # (D − A2) · dD/dθ1 = 0
    A2 = (a2x, z_a2)
    H = (0.0, E[1] - fr.levelling_link_head_drop_m)
    dE = (0.0, L1 * c1 + L2 * c2 * dt2)
    dB = (-L1 * s1, L1 * c1)
    # (H − f B) · (dE − f dB) = 0 with B · dB = 0: linear in f
    f = (H[0] * dE[0] + H[1] * dE[1]) / (H[0] * dB[0] + H[1] * dB[1] + B[0] * dE[0] + B[1] * dE[1])
    G = (f * B[0], f * B[1])
    return Design(t1, t2, A2, math.dist(A2, D), math.dist(G, H), f, B, D, E, G, H)


def _circles(p0: tuple, r0: float, p1: tuple, r1: float, near: tuple) -> tuple[float, float]:
    """The intersection of circle (p0, r0) and circle (p1, r1) nearest to ``near``."""
    dx, dz = p1[0] - p0[0], p1[1] - p0[1]
    dist = math.hypot(dx, dz)
    a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist)
    h = math.sqrt(r0 * r0 - a * a)
    bx, bz = p0[0] + a * dx / dist, p0[1] + a * dz / dist
    options = ((bx - h * dz / dist, bz + h * dx / dist), (bx + h * dz / dist, bz - h * dx / dist))
    return min(options, key=lambda p: math.dist(p, near))


class Frame:
    """Planar frame + head: configuration and its θ1-derivatives (reduced kinematics)."""

    def __init__(self, params: Any) -> None:
        fr, hd = params.frame, params.head
        self.fr, self.g = fr, design(fr)
        t = BAR_SECTION_M
        L1, L2 = fr.lower_arm_length_m, fr.upper_arm_length_m
        #: (mass, pitch inertia about the centre of mass) of lower arm, upper arm, rod,
        #: link, head — in the order of :meth:`_config`'s bodies
        self.bodies = (
            (fr.lower_arm_mass_kg, fr.lower_arm_mass_kg * (L1**2 + t**2) / 12.0),
            (fr.upper_arm_mass_kg, fr.upper_arm_mass_kg * (L2**2 + t**2) / 12.0),
            (fr.coupling_rod_mass_kg, fr.coupling_rod_mass_kg * (self.g.rod_m**2 + t**2) / 12),
            (fr.levelling_link_mass_kg, fr.levelling_link_mass_kg * (self.g.link_m**2 + t**2) / 12),
            (hd.mass_kg, hd.pitch_inertia_kgm2),
        )
        self._coefficients = self._fit()

    def _config(self, theta1: float) -> np.ndarray:
        """[E_x, E_z, φ, then (x, z, angle) of each body's centre of mass] at θ1."""
        fr, g = self.fr, self.g
        B = (fr.lower_arm_length_m * math.cos(theta1), fr.lower_arm_length_m * math.sin(theta1))
        D = _circles(B, fr.upper_arm_extension_m, g.A2, g.rod_m, g.D)
        scale = fr.upper_arm_length_m / fr.upper_arm_extension_m
        E = (B[0] - scale * (D[0] - B[0]), B[1] - scale * (D[1] - B[1]))
        G = (g.link_fraction * B[0], g.link_fraction * B[1])
        drop = fr.levelling_link_head_drop_m
        H = _circles(E, drop, G, g.link_m, (E[0], E[1] - drop))
        phi = math.atan2(H[0] - E[0], E[1] - H[1])  # H − E = R(φ) (0, −drop)

        def bar(p: tuple, q: tuple) -> tuple[float, float, float]:
            return 0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), math.atan2(q[1] - p[1], q[0] - p[0])

        return np.array(
            [
                E[0], E[1], phi,
                *bar((0.0, 0.0), B), *bar(B, E), *bar(g.A2, D), *bar(G, H),
                E[0], E[1], phi,
            ]
        )  # fmt: skip

    def state(self, theta1: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Configuration, its first and its second derivative in θ1 (Chebyshev interpolant)."""
        if abs(theta1 - self.g.theta1_rad) > THETA1_RANGE_RAD:
            raise ValueError(f"lower-arm angle {theta1} rad left the interpolated range")
        x = (theta1 - self.g.theta1_rad) / THETA1_RANGE_RAD
        basis = np.cos(np.arange(CHEB_POINTS) * math.acos(x))  # T_k(x)
        return tuple(basis @ coef for coef in self._coefficients)

    def _fit(self) -> tuple[np.ndarray, ...]:
        nodes = np.cos(np.pi * (np.arange(CHEB_POINTS) + 0.5) / CHEB_POINTS)
        samples = np.array([self._config(self.g.theta1_rad + THETA1_RANGE_RAD * u) for u in nodes])
        coef = np.polynomial.chebyshev.chebfit(nodes, samples, CHEB_POINTS - 1)
        d1 = np.polynomial.chebyshev.chebder(coef, 1, scl=1 / THETA1_RANGE_RAD)
        d2 = np.polynomial.chebyshev.chebder(coef, 2, scl=1 / THETA1_RANGE_RAD)
        return (
            coef,
            np.vstack([d1, np.zeros((1, d1.shape[1]))]),
            np.vstack([d2, np.zeros((2, d2.shape[1]))]),
        )


def _ramp(x: float, e: float) -> float:
    """C¹ ramp: 0 below −e, x above e, the parabola (x + e)²/(4e) between."""
    if x > e:
        return x
    if x < -e:
        return 0.0
    return (x + e) ** 2 / (4.0 * e)


def suspension_N(hs: Any, z: float, zdot: float) -> float:
    """Head-suspension force on the strip [N] (up) at compression z [m], rate ż [m/s]."""
    e = hs.end_stop_smoothing_m
    spring = (
        hs.preload_N
        + hs.stiffness_N_per_m * z
        + (hs.end_stop_stiffness_N_per_m - hs.stiffness_N_per_m)
        * _ramp(z - hs.end_stop_distance_m, e)
        + hs.progressive_stiffness_N_per_m3 * z**3
    )
    damping = (
        hs.viscous_damping_Ns_per_m * zdot
        + hs.quadratic_damping_Ns2_per_m2 * zdot * abs(zdot)
        + hs.friction_N * math.tanh(zdot / hs.friction_regularisation_velocity_m_per_s)
    )
    return spring + damping - hs.top_stop_stiffness_N_per_m * _ramp(-z - e, e)


def contact_N(cp: Any, penetration_m: float) -> float:
    """Penalty contact force [N]: 0 until contact, k_c (δ − e_c) beyond 2 e_c, C¹ between."""
    e = cp.contact_smoothing_m
    return cp.contact_stiffness_N_per_m * _ramp(penetration_m - e, e)


class Line:
    """The lumped line's shape functions, written from its documented formulas."""

    def __init__(self, cp: Any) -> None:
        self.cp = cp
        L = cp.span_length_m
        self.n = math.log(0.5) / (2.0 * math.log(math.cos(math.pi * cp.pole_peak_half_width_m / L)))
        # mean of cos^(2n) over a period, closed form Γ(n + ½) / (√π Γ(n + 1))
        self.peak_mean = math.exp(
            math.lgamma(self.n + 0.5) - math.lgamma(self.n + 1.0)
        ) / math.sqrt(math.pi)

    def stiffness_N_per_m(self, x: float) -> float:
        cp, L = self.cp, self.cp.span_length_m
        return cp.mean_stiffness_N_per_m * (
            1.0
            + cp.span_stiffness_variation * math.cos(2 * math.pi * x / L)
            + cp.pole_stiffness_peak * ((math.cos(math.pi * x / L) ** 2) ** self.n - self.peak_mean)
            + cp.dropper_stiffness_variation * math.cos(2 * math.pi * x / cp.dropper_spacing_m)
        )

    def rest_m(self, x: float) -> float:
        return -self.cp.presag_m * math.sin(math.pi * x / self.cp.span_length_m) ** 2

    def zigzag_m(self, x: float) -> float:
        cp = self.cp
        return (
            cp.zigzag_amplitude_m
            * (2 / math.pi)
            * math.asin(math.cos(math.pi * x / cp.span_length_m))
        )

    def quasi_static_m(self, x: float, force_N: float) -> float:
        """Wire height change under a constant force: Y(x) + F / K_c(x)."""
        return self.rest_m(x) + force_N / self.stiffness_N_per_m(x)


@dataclass(frozen=True)
class Solution:
    """Reference time series at the requested times."""

    time_s: np.ndarray
    head_height_m: np.ndarray
    strip_height_m: dict[str, np.ndarray]
    contact_force_N: dict[str, np.ndarray]


class Pantograph:
    """The WBL88 in reduced coordinates q = (θ1, ζ_f, ρ_f, ζ_r, ρ_r) under a prescribed wire.

    ``wire_m(i, t)`` is the prescribed wire height change above strip i (0 front, 1 rear)
    [m], measured as the lumped line measures it (0 = undeflected wire at a pole).
    """

    STRIPS = ("front", "rear")

    def __init__(self, params: Any, speed_kmh: float) -> None:
        self.v = speed_kmh / 3.6
        fr, hd, hs, cp = params.frame, params.head, params.head_suspension, params.catenary
        self.hd, self.hs, self.cp = hd, hs, cp  # the groups (a Parameters lookup is slow)
        self.frame, self.line = Frame(params), Line(cp)
        total = fr.static_uplift_N + fr.aero_uplift_coefficient_N_per_kmh2 * speed_kmh**2
        self.static_N = 0.5 * total
        self.uplift_N = total + G_M_PER_S2 * (hd.mass_kg + 2 * hd.strip_mass_kg)
        weight = hd.strip_mass_kg * G_M_PER_S2
        self.comp0 = brentq(
            lambda z: 2 * suspension_N(hs, z, 0.0) - self.static_N - weight, -0.01, 0.5, xtol=1e-15
        )
        pen0 = brentq(lambda d: contact_N(cp, d) - self.static_N, 0.0, 1.0, xtol=1e-16)
        self.x_strip = (0.5 * hd.strip_spacing_m, -0.5 * hd.strip_spacing_m)
        self.z_strip = hd.strip_height_above_pivot_m - self.comp0  # strip centre above E
        L, w, t = STRIP_SECTION_M, hd.strip_length_m, STRIP_SECTION_M
        m = hd.strip_mass_kg
        self.strip_inertia = tuple(m / 12 * np.array([w * w + t * t, L * L + t * t, L * L + w * w]))
        g = self.frame.g
        self.wire_ref = [
            g.E[1] + self.z_strip - pen0 - self.wire_m(i, 0.0) for i in range(2)
        ]  # wire height at w = 0, so that the contact carries the static force at t = 0
        self.arm_lever = fr.damper_lever_arm_m
        self.frame_damping = fr.frame_damping_Ns_per_m
        self.head_weight_N = hd.mass_kg * G_M_PER_S2

    def x_m(self, i: int, t: float) -> float:
        """Position of strip i along the line (the head centre starts at a pole)."""
        return self.v * t + self.x_strip[i]

    def wire_m(self, i: int, t: float) -> float:
        """Prescribed wire height change above strip i: the line's quasi-static shape."""
        return self.line.quasi_static_m(self.x_m(i, t), self.static_N)

    def _strip(self, k: int, q, qd, c, cd, cdd, t: float, M, rhs) -> None:
        """Add strip k's inertia and forces to M and rhs = Q − h (scalars: x–z plane + roll).

        Centre of mass p = E + R(φ) (x_k, 0, z_k + ζ); body angular velocity
        ω = (ρ̇, −ψ̇ cos ρ, ψ̇ sin ρ) with ψ̇ = φ' θ̇1 (head pitch rate, φ' = dφ/dθ1).
        """
        hd, hs = self.hd, self.hs
        m, (ix, iy, iz) = hd.strip_mass_kg, self.strip_inertia
        jz, jr = 1 + 2 * k, 2 + 2 * k
        zeta, rho, zd, rd, td = q[jz], q[jr], qd[jz], qd[jr], qd[0]
        cp, sp = math.cos(c[2]), math.sin(c[2])
        dphi, ddphi = cd[2], cdd[2]
        lx, lz = self.x_strip[k], self.z_strip + zeta
        rx, rz = lx * cp - lz * sp, lx * sp + lz * cp  # R local
        dx, dz = -lx * sp - lz * cp, lx * cp - lz * sp  # dR/dφ local
        v0x, v0z = cd[0] + dx * dphi, cd[1] + dz * dphi  # ∂p/∂θ1
        vzx, vzz = -sp, cp  # ∂p/∂ζ = R e_z
        w2, cross = (dphi * td) ** 2, 2 * dphi * td * zd
        a0x = cdd[0] * td * td - rx * w2 + dx * ddphi * td * td - cp * cross
        a0z = cdd[1] * td * td - rz * w2 + dz * ddphi * td * td - sp * cross
        fx, fz = -m * a0x, -m * a0z - m * G_M_PER_S2  # gravity − inertia (velocity part)
        cr, sr = math.cos(rho), math.sin(rho)
        psid, psidd = dphi * td, ddphi * td * td
        euler = (  # I α0 + ω × I ω in the strip frame
            psid * psid * sr * cr * (iy - iz),
            iy * (-psidd * cr + psid * rd * sr) + psid * sr * rd * (ix - iz),
            iz * (psidd * sr + psid * rd * cr) + psid * cr * rd * (ix - iy),
        )
        M[0, 0] += m * (v0x * v0x + v0z * v0z) + dphi * dphi * (iy * cr * cr + iz * sr * sr)
        M[0, jz] += m * (v0x * vzx + v0z * vzz)
        M[jz, 0] = M[0, jz]
        M[jz, jz] += m
        M[jr, jr] += ix
        rhs[0] += v0x * fx + v0z * fz - dphi * (-cr * euler[1] + sr * euler[2])
        rhs[jz] += vzx * fx + vzz * fz
        rhs[jr] -= euler[0]
        a_s = hd.suspension_lateral_offset_m
        for y in (a_s, -a_s):
            force = suspension_N(hs, self.comp0 - zeta - y * sr, -zd - y * cr * rd)
            rhs[jz] += force
            rhs[jr] += force * y * cr
        # contact at the zig-zag position y_c on the strip; force −F_c e_z at that point
        yc = self.line.zigzag_m(self.x_m(k, t))
        px, pz = lx, lz + yc * sr  # the point in head axes (its y = y_c cos ρ)
        height = c[1] + px * sp + pz * cp
        force = contact_N(self.cp, height - self.wire_ref[k] - self.wire_m(k, t))
        rhs[0] -= force * (cd[1] + (px * cp - pz * sp) * dphi)
        rhs[jz] -= force * cp
        rhs[jr] -= force * yc * cr * cp

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """First-order form: y = (q, q̇)."""
        q, qd = y[:5].tolist(), y[5:].tolist()
        c, cd, cdd = (a.tolist() for a in self.frame.state(q[0]))
        M, rhs = np.zeros((5, 5)), [0.0] * 5
        td = qd[0]
        inertia_00, velocity_0 = 0.0, 0.0
        for n, (m, inertia) in enumerate(self.frame.bodies):
            i = 3 + 3 * n
            inertia_00 += m * (cd[i] ** 2 + cd[i + 1] ** 2) + inertia * cd[i + 2] ** 2
            velocity_0 += (
                m * (cd[i] * cdd[i] + cd[i + 1] * cdd[i + 1]) + inertia * cd[i + 2] * cdd[i + 2]
            )
        M[0, 0] = inertia_00
        rhs[0] = (self.uplift_N - self.head_weight_N) * cd[1] - velocity_0 * td * td
        lever = self.arm_lever * math.cos(q[0] - self.frame.g.theta1_rad)
        rhs[0] -= self.frame_damping * lever * lever * td
        for k in range(2):
            self._strip(k, q, qd, c, cd, cdd, t, M, rhs)
        return np.concatenate([qd, np.linalg.solve(M, rhs)])

    def outputs(self, t: float, y: np.ndarray) -> tuple[float, list[float], list[float]]:
        """Head height, strip centre heights and contact forces at one state."""
        q = y[:5]
        c = self.frame._config(q[0])
        cp, sp = math.cos(c[2]), math.sin(c[2])
        heights, forces = [], []
        for k in range(2):
            lx, lz = self.x_strip[k], self.z_strip + q[1 + 2 * k]
            heights.append(c[1] + lx * sp + lz * cp)
            pz = lz + self.line.zigzag_m(self.x_m(k, t)) * math.sin(q[2 + 2 * k])
            pen = c[1] + lx * sp + pz * cp - self.wire_ref[k] - self.wire_m(k, t)
            forces.append(contact_N(self.cp, pen))
        return c[1], heights, forces

    def solve(self, t_eval: np.ndarray, rtol: float = 1e-9) -> Solution:
        """Integrate from the static state at rest (as the Exudyn model starts)."""
        y0 = np.zeros(10)
        y0[0] = self.frame.g.theta1_rad
        sol = solve_ivp(
            self.rhs, (0.0, float(t_eval[-1])), y0, method="DOP853", t_eval=t_eval,
            rtol=rtol, atol=1e-12,
        )  # fmt: skip
        if not sol.success:
            raise RuntimeError(sol.message)
        rows = [self.outputs(t, y) for t, y in zip(sol.t, sol.y.T, strict=True)]
        return Solution(
            sol.t,
            np.array([r[0] for r in rows]),
            {s: np.array([r[1][k] for r in rows]) for k, s in enumerate(self.STRIPS)},
            {s: np.array([r[2][k] for r in rows]) for k, s in enumerate(self.STRIPS)},
        )
