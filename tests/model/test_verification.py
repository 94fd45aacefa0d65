"""(a) Verification: reduced configuration in Exudyn vs an independent scipy implementation.

Reduced configuration: head locked, each strip in pure heave on two suspensions, one catenary
mass per strip. Per strip (z strip height, w wire height change, x = v t + x0)::

    m_s z''    = 2 F_susp(z_top − z, −z') − m_s g − F_c
    m_c(x) w'' = −K_c(x)(w − Y(x)) − C_c w' + F_c
    F_c     = contact_force(z − (H_ref + w))

The scipy side re-derives the static initial state and writes K_c(x), Y(x) from the
formulas in the catenary module docstring (not from the model code); it shares only the
suspension and contact force laws, which test_forces.py checks separately. The Exudyn side
exercises the assembly: markers, joints, connector signs, moving contact, solver.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from panto_doe.model import RunConditions, load_parameter_set, simulate
from panto_doe.model.forces import PYTHON_MATH, contact_force, suspension_force
from panto_doe.model.pantograph.wbl88 import REDUCED_PIVOT_HEIGHT_M

G = 9.81
# 120 km/h: with the head locked the strips cannot follow the pole stiffness peaks at higher
# speed; from about 140 km/h the reduced system bounces (30-40 % contact loss at 150-220 km/h,
# Table 1 set), a non-smooth regime in which two integrators agree only statistically. The
# verification of the equations is done where the solution is smooth (asserted below); the
# time-step convergence of the full model at 220/300 km/h is test_convergence.py's job.
SPEED_KMH = 120.0
N_SPANS, EVAL = 6, (3, 5)  # shorter than the paper's 12 to keep the test fast; same window length


def _catenary_functions(cp):
    """K_c(x), Y(x) written from the formulas in the catenary module docstring."""
    L = cp.span_length_m
    n = math.log(0.5) / (2.0 * math.log(math.cos(math.pi * cp.pole_peak_half_width_m / L)))
    theta = np.linspace(0.0, np.pi, 200001)
    pbar = np.trapezoid((np.cos(theta) ** 2) ** n, theta) / np.pi

    def k_and_y(x: float) -> tuple[float, float]:
        return _stiffness(cp, x, n, pbar), -cp.presag_m * math.sin(math.pi * x / L) ** 2

    return k_and_y


def _stiffness(cp, x: float, n: float, pbar: float) -> float:
    L = cp.span_length_m
    return cp.mean_stiffness_N_per_m * (
        1
        + cp.span_stiffness_variation * math.cos(2 * math.pi * x / L)
        + cp.pole_stiffness_peak * ((math.cos(math.pi * x / L) ** 2) ** n - pbar)
        + cp.dropper_stiffness_variation * math.cos(2 * math.pi * x / cp.dropper_spacing_m)
    )


def scipy_reference(params, speed_kmh: float, n_spans: int, dt_out: float):
    hs, hd, cp, fr = params.head_suspension, params.head, params.catenary, params.frame
    v = speed_kmh / 3.6
    per_strip = 0.5 * (fr.static_uplift_N + fr.aero_uplift_coefficient_N_per_kmh2 * speed_kmh**2)
    z_top = REDUCED_PIVOT_HEIGHT_M + hd.strip_height_above_pivot_m
    comp0 = brentq(
        lambda c: 2 * suspension_force(PYTHON_MATH, c, 0.0, hs) - per_strip - hd.strip_mass_kg * G,
        -0.01,
        0.5,
        xtol=1e-14,
    )
    pen0 = brentq(lambda d: contact_force(PYTHON_MATH, d, cp) - per_strip, 0.0, 1.0, xtol=1e-16)
    x0s = (0.5 * hd.strip_spacing_m, -0.5 * hd.strip_spacing_m)
    _catenary = _catenary_functions(cp)
    y0, H_ref = [], []
    for x0 in x0s:
        k0, Y0 = _catenary(x0)
        w0 = Y0 + per_strip / k0
        z0 = z_top - comp0
        H_ref.append(z0 - pen0 - w0)
        y0 += [z0, 0.0, w0, 0.0]

    def mass(x: float) -> float:  # m_c(x) = m_c [1 + b cos(2πx/L)]
        return cp.mass_kg * (1 + cp.mass_variation * math.cos(2 * math.pi * x / cp.span_length_m))

    def rhs(t, y):
        out = np.empty(8)
        for i, x0 in enumerate(x0s):
            z, zd, w, wd = y[4 * i : 4 * i + 4]
            x = v * t + x0
            k, Y = _catenary(x)
            fc = contact_force(PYTHON_MATH, z - (H_ref[i] + w), cp)
            fs = suspension_force(PYTHON_MATH, z_top - z, -zd, hs)
            out[4 * i : 4 * i + 4] = (
                zd,
                (2 * fs - hd.strip_mass_kg * G - fc) / hd.strip_mass_kg,
                wd,
                (-k * (w - Y) - cp.damping_Ns_per_m * wd + fc) / mass(x),
            )
        return out

    t_end = n_spans * cp.span_length_m / v
    t_eval = np.arange(0.0, t_end, dt_out)
    sol = solve_ivp(rhs, (0, t_end), y0, method="DOP853", t_eval=t_eval, rtol=1e-9, atol=1e-12)
    assert sol.success
    forces = []
    for i in range(2):
        z, w = sol.y[4 * i], sol.y[4 * i + 2]
        pen = z - (H_ref[i] + w)
        forces.append(np.array([contact_force(PYTHON_MATH, p, cp) for p in pen]))
    return sol.t, forces[0], forces[1]


@pytest.mark.slow
@pytest.mark.parametrize("mass_variation", [0.0, 0.2])
def test_reduced_model_matches_scipy_reference(mass_variation):
    params = load_parameter_set("larsson_drugge_table1").with_overrides(
        {"catenary.mass_variation": mass_variation}
    )
    run = RunConditions(
        speed_kmh=SPEED_KMH, configuration="reduced", n_spans=N_SPANS, eval_spans=EVAL
    )
    result = simulate(params, run)
    t, f_front, f_rear = scipy_reference(params, SPEED_KMH, N_SPANS, result.run.time_step_s)
    x = t * SPEED_KMH / 3.6
    L = params.catenary.span_length_m
    window = (x >= EVAL[0] * L) & (x < EVAL[1] * L)
    for name, ref in (("front", f_front), ("rear", f_rear)):
        assert result.metrics[name]["loss_share"] == 0.0, "verification regime must keep contact"
        m_ref, s_ref = ref[window].mean(), ref[window].std()
        m_exu, s_exu = result.metrics[name]["mean_N"], result.metrics[name]["std_N"]
        dm, ds = 100 * (m_exu / m_ref - 1), 100 * (s_exu / s_ref - 1)
        print(
            f"{name}: F_m exudyn {m_exu:.4f} scipy {m_ref:.4f} ({dm:+.3f} %),"
            f" sigma exudyn {s_exu:.4f} scipy {s_ref:.4f} ({ds:+.3f} %)"
        )
        # 1 %: the brief's verification target; Exudyn runs at the project step h = 1e-3 s
        assert m_exu == pytest.approx(m_ref, rel=0.01)
        assert s_exu == pytest.approx(s_ref, rel=0.01)
