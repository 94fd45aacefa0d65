"""3D matplotlib figure of the built model, drawn from the geometry the model itself records.

``model_figure(parameters, run, path)`` builds the Exudyn system (``build_model``), takes the
body extents, joint positions, suspension end points and catenary-mass positions from
``BuiltModel.drawing`` (the same numbers the bodies were created with) and writes a PNG.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from panto_doe.figure_files import new_figure, write_figure
from panto_doe.model.assembly import build_model
from panto_doe.model.catenary import fe
from panto_doe.model.catenary import lumped as cat
from panto_doe.model.forces import NUMPY_MATH
from panto_doe.model.parameters import Parameters
from panto_doe.model.run import RunConditions

BODY_COLOURS = {
    "lower_arm": "tab:blue",
    "upper_arm": "tab:cyan",
    "coupling_rod": "tab:purple",
    "levelling_link": "tab:pink",
    "head": "tab:orange",
    "front_strip": "black",
    "rear_strip": "dimgray",
}
JOINT_MARKERS = {"revolute": "o", "spherical": "s", "generic": "^", "damper": "D"}


def model_figure(
    parameters: Parameters, run: RunConditions | None = None, path: str | Path = "model.png"
) -> Path:
    """Draw the built model in 3D and write it as PNG to ``path`` (atomically)."""
    run = run or RunConditions(speed_kmh=220.0)
    model = build_model(parameters, run)
    try:
        drawing = model.drawing
    finally:
        model.reset()
    fig = new_figure((9, 7))
    ax = fig.add_subplot(projection="3d")
    for name, body in drawing["bodies"].items():
        p0, p1 = body["extent"]
        ax.plot(*np.column_stack([p0, p1]), color=BODY_COLOURS.get(name, "gray"), lw=4, label=name)
    for kind, marker in JOINT_MARKERS.items():
        points = np.array([j["position"] for j in drawing["joints"] if j["kind"] == kind])
        if len(points):
            ax.scatter(
                *points.T,
                marker=marker,
                s=40,
                color="red",
                label="frame damper" if kind == "damper" else f"{kind} joint",
            )
    for i, s in enumerate(drawing["suspensions"]):
        ax.plot(
            *np.column_stack([s["top"], s["bottom"]]),
            color="green",
            lw=2,
            label="head suspension" if i == 0 else None,
        )
    cp = parameters.catenary
    for i, c in enumerate(drawing["contacts"]):
        z0 = c["wire_height_ref_m"] + c["w0_m"]
        ax.scatter(
            [c["x_m"]],
            [c["y_m"]],
            [z0 + 0.05],
            marker="s",
            s=120,
            color="saddlebrown",
            label="catenary mass m_c" if i == 0 else None,
        )
        ax.plot([c["x_m"]] * 2, [c["y_m"]] * 2, [z0, z0 + 0.05], color="saddlebrown", lw=1)
    xs = np.linspace(-1.0, 1.0, 50)
    wire_z = drawing["contacts"][0]["wire_height_ref_m"] + drawing["contacts"][0]["w0_m"]
    ax.plot(
        xs,
        cat.zigzag_m(NUMPY_MATH, xs, cp),
        np.full_like(xs, wire_z),
        color="goldenrod",
        lw=1.5,
        label="contact wire (zig-zag)",
    )
    ax.set_xlabel("x (running direction) [m]")
    ax.set_ylabel("y (lateral) [m]")
    ax.set_zlabel("z [m]")
    ax.set_box_aspect((2.0, 1.5, 2.2))
    ax.view_init(elev=18, azim=-60)
    ax.set_title(f"panto_doe model ({parameters.name}, {run.configuration})")
    ax.legend(loc="upper left", fontsize=7)
    return _write_png(fig, path)


def line_figure(parameters: Parameters, n_spans: int = 2, path: str | Path = "line.png") -> Path:
    """Draw the solved static shape of an FE line (``catenary.model: fe``): contact and
    messenger wire heights, droppers, supports; heights exaggerated against the length."""
    design = fe.static_design(parameters.catenary, n_spans)
    cp, x = parameters.catenary, design.mesh.x_m
    q = design.q_m.reshape(-1, 4)
    contact, messenger = 1e3 * q[:, fe.CW_W], 1e3 * (q[:, fe.MW_W] + cp.encumbrance_m)
    fig = new_figure((9, 3.6))
    ax = fig.subplots()
    ax.plot(x, messenger, color="tab:blue", lw=1.2, label="messenger wire")
    ax.plot(x, contact, color="goldenrod", lw=1.5, label="contact wire")
    for i, node in enumerate(design.dropper_nodes):
        ax.plot(
            [x[node]] * 2,
            [contact[node], messenger[node]],
            color="gray",
            lw=0.7,
            label="droppers (solved lengths)" if i == 0 else None,
        )
    supports = x[design.mesh.support >= 0]
    ax.scatter(supports, np.zeros_like(supports), marker="^", color="k", label="steady arms")
    ax.scatter(supports, np.full_like(supports, 1e3 * cp.encumbrance_m), marker="v", color="k")
    ax.set_xlabel("position along the line [m]")
    ax.set_ylabel("height above the contact wire at a support [mm]")
    ax.set_title(f"{parameters.name}: static shape under gravity (presag {1e3 * cp.presag_m:g} mm)")
    ax.grid(alpha=0.3)
    ax.legend(loc="center right", fontsize=7)
    return _write_png(fig, path)


def _write_png(fig: Figure, path: str | Path) -> Path:
    """``fig`` as the PNG ``path`` (its suffix, ``.png``, is the format's), tight-cropped."""
    target = Path(path)
    return write_figure(fig, target.with_suffix(""), ("png",), dpi=120, bbox_inches="tight")[0]
