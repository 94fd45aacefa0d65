"""The figure of one run (``panto-doe simulate --figure``): every contact point's own F_m
and F_m ± 3σ in its curve's colour, not the total's statistics over the per-strip curves."""

from __future__ import annotations

import numpy as np

from panto_doe.report.figures import contact_force_figure


def _statistics(force: np.ndarray) -> dict[str, float]:
    mean, std = float(force.mean()), float(force.std())
    return {
        "mean_N": mean,
        "std_N": std,
        "stat_max_N": mean + 3 * std,
        "stat_min_N": mean - 3 * std,
    }


def test_each_strip_carries_its_own_statistics_in_its_colour():
    x = np.linspace(0.0, 120.0, 601)
    front = 60 + 10 * np.sin(x / 3)
    rear = 40 + 4 * np.cos(x / 5)
    columns = {"position_m": x, "contact_force_front_N": front, "contact_force_rear_N": rear}
    metrics = {
        "front": _statistics(front),
        "rear": _statistics(rear),
        "total": _statistics(front + rear),
    }
    axes = contact_force_figure(columns, metrics, (30.0, 90.0)).axes[0]
    curves = {line.get_label(): line for line in axes.get_lines() if len(line.get_xdata()) > 2}
    levels = {}
    for line in axes.get_lines():
        y = np.unique(line.get_ydata())
        if len(line.get_xdata()) == 2 and len(y) == 1:
            levels.setdefault(line.get_color(), set()).add(round(float(y[0]), 9))
    for name in ("front", "rear"):
        expected = {round(metrics[name][k], 9) for k in ("mean_N", "stat_max_N", "stat_min_N")}
        assert levels[curves[name].get_color()] == expected
    total = {round(metrics["total"][k], 9) for k in ("mean_N", "stat_max_N", "stat_min_N")}
    assert not total & set().union(*levels.values())  # the total's level is not drawn
    assert f"F_m = {metrics['total']['mean_N']:.1f} N" in axes.get_title()  # stated once
