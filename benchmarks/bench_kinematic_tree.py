"""Cost probe of a minimal-coordinate WBL88 on Exudyn's ObjectKinematicTree.

Not a model: it measures what the items of a minimal-coordinate formulation of the WBL88
cost in Exudyn, to decide whether that lever can reach goal 2 (benchmarks/bench_model.py:
the redundant formulation, 44 ODE2 + 45 algebraic coordinates, costs ~110 CPU-ms per
simulated second at the default step; goal ≤ ~26).

The tree (9 joint coordinates, built from
:func:`panto_doe.model.pantograph.wbl88_geometry.frame_geometry`
with the WBL88's masses and inertias): lower arm (revolute y at A), upper arm (revolute at
B), head (revolute at E), coupling rod (revolute at A2), levelling link (revolute at G on
the lower arm), per strip a prismatic z link on the head and a revolute x (roll) link. The
four-bar and the levelling loop are closed by a JointSpherical with x and z constrained
(2 equations each) between MarkerKinematicTreeRigid markers. Gravity of head and strips and
the raising force act as constant link forces; a joint stiffness on the lower arm stands in
for the catenary stiffness the real contact would carry to the head (see below). The
project's lumped catenary is added unchanged under the strips (by ``build_model``, the WBL88
builder swapped for the tree's).

What blocks a faithful formulation (and makes this a cost probe): the catenary's contact
needs a coordinate whose value is the contact point's absolute height
(:class:`panto_doe.model.catenary.ContactPoint`), and no tree coordinate or marker gives
one: the height is a nonlinear function of five joint coordinates, and Exudyn 1.13.6
refuses a MarkerBodiesRelativeTranslationCoordinate on the tree (ModelError: the body "must
provide position at a local point, as a rigid body or mass point does"). A distance
connector on tree markers would carry it, at the cost the ``tree_markers`` row shows. Here
the contact acts on the strip's heave coordinate relative to the head: the cost of one
coordinate connector as in the real model, not its physics. Newton iterations per step are
therefore indicative only; the CPU time per Newton iteration is the figure to compare.

Variants
--------
full         the project's WBL88 (default RunConditions), for comparison
reduced      the project's reduced configuration (head locked, strips in heave)
tree_bare    the tree and the catenary, no loop closures, no suspensions, no frame damper
tree_closed  tree_bare with the two loop closures
tree_markers tree_closed with the four suspensions and the frame damper as
             ObjectConnectorSpringDamper (symbolic user functions) on tree markers
tree_forces  tree_closed with the suspensions and the frame damper as the tree's Python
             forceUserFunction (joint-space forces of the same laws)
tree_jac     tree_forces with a Jacobian update every step (1 Newton iteration a step
             instead of ~3)

Prints per variant the median CPU time per simulated second (``time.process_time``, build
and solve) of ``--repeats`` interleaved runs, its ratio to ``full``, Newton iterations per
step, Jacobian updates and the CPU time per Newton iteration.

Usage: ``python benchmarks/bench_kinematic_tree.py [--repeats 3] [--spans 12]``
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import statistics
import time
from typing import Any
from unittest import mock

import numpy as np

from panto_doe.model import RunConditions, build_model, load_parameter_set
from panto_doe.model.assembly import BuiltModel
from panto_doe.model.builder import GRAVITY_M_PER_S2, Builder
from panto_doe.model.exudyn_loader import load_exudyn
from panto_doe.model.forces import PYTHON_MATH, frame_force, math_namespace, suspension_force
from panto_doe.model.interface import ContactPoint
from panto_doe.model.pantograph import PANTOGRAPH_KINDS
from panto_doe.model.pantograph.wbl88 import (
    STRIPS,
    _box_inertia,
    _frame_along,
    _xz,
    static_state,
)
from panto_doe.model.pantograph.wbl88_geometry import frame_geometry, head_path
from panto_doe.model.simulate import end_time_s, solver_settings

SPEED_KMH = 220.0
#: name -> (what is built, Jacobian update every step instead of modified Newton's reuse)
VARIANTS = {
    "full": ("full", False),
    "reduced": ("reduced", False),
    "tree_bare": ("tree_bare", False),
    "tree_closed": ("tree_closed", False),
    "tree_markers": ("tree_markers", False),
    "tree_forces": ("tree_forces", False),
    "tree_jac": ("tree_forces", True),
}
ANCHOR_M = 1.0  # distance connectors' anchor above the strip end: the line stays vertical


class _Tree:
    """Link lists of the ObjectKinematicTree (all joint frames aligned with the world)."""

    def __init__(self) -> None:
        self.types: list[Any] = []
        self.parents: list[int] = []
        self.offsets: list[list[float]] = []
        self.masses: list[float] = []
        self.coms: list[list[float]] = []
        self.inertias: list[list[list[float]]] = []

    def link(self, kind: Any, parent: int, offset: Any, mass: float, com: Any, inertia: Any) -> int:
        self.types.append(kind)
        self.parents.append(parent)
        self.offsets.append([float(v) for v in offset])
        self.masses.append(float(mass))
        self.coms.append([float(v) for v in com])
        self.inertias.append(np.asarray(inertia, float).tolist())
        return len(self.types) - 1

    def arm(self, parent: int, offset: Any, p0: Any, p1: Any, mass: float, width: float) -> int:
        R = _frame_along(p1 - p0)
        inertia = _box_inertia(mass, float(np.linalg.norm(p1 - p0)), width, 0.05)
        kind = load_exudyn().JointType.RevoluteY
        return self.link(kind, parent, offset, mass, 0.5 * (p0 + p1) - p0, R @ inertia @ R.T)


def _frame_tree(b: Builder, p: Any, tree: _Tree) -> dict[str, Any]:
    """Frame and head links; the hinge points and link indices by name."""
    fr, hd = p.frame, p.head
    g = frame_geometry(fr)
    pts = {k: _xz(getattr(g, k)) for k in ("A", "B", "E", "D", "A2", "G", "H")}
    A, B, E, D, A2, G, H = (pts[k] for k in ("A", "B", "E", "D", "A2", "G", "H"))
    lower = tree.arm(-1, A, A, B, fr.lower_arm_mass_kg, fr.arm_lateral_width_m)
    upper = tree.arm(lower, B - A, B, E, fr.upper_arm_mass_kg, fr.arm_lateral_width_m)
    head_inertia = np.diag([hd.roll_inertia_kgm2, hd.pitch_inertia_kgm2, hd.yaw_inertia_kgm2])
    kind = load_exudyn().JointType.RevoluteY
    head = tree.link(kind, upper, E - B, hd.mass_kg, np.zeros(3), head_inertia)
    rod = tree.arm(-1, A2, A2, D, fr.coupling_rod_mass_kg, 0.05)
    link = tree.arm(lower, G - A, G, H, fr.levelling_link_mass_kg, 0.05)
    return {**pts, "lower": lower, "upper": upper, "head": head, "rod": rod, "link": link}


def _head_holding_stiffness(b: Builder, p: Any, lower: int, n: int) -> list[float]:
    """Joint stiffnesses: on the lower arm the catenary's mean stiffness seen at the head,
    K_0 (dz_E/dθ1)²; zero elsewhere.

    The probe's contact acts on the strips' heave relative to the head, so without this the
    frame would have no restoring force and drift (the real contact carries the catenary's
    stiffness to the head).
    """
    g = frame_geometry(p.frame)
    step = 1e-6
    z = head_path(p.frame, g, np.array([-step, step]))[:, 1]
    stiffness = [0.0] * n
    stiffness[lower] = p.catenary.mean_stiffness_N_per_m * ((z[1] - z[0]) / (2 * step)) ** 2
    return stiffness


def _strip_links(
    b: Builder, p: Any, tree: _Tree, frame: dict[str, Any], compression_m: float
) -> list:
    """(prismatic link, roll link, top-stop point relative to E) of each strip."""
    hd, JT = p.head, load_exudyn().JointType
    inertia = _box_inertia(hd.strip_mass_kg, 0.04, hd.strip_length_m, 0.04)
    out = []
    for sign in (1.0, -1.0):
        top = np.array([sign * 0.5 * hd.strip_spacing_m, 0.0, hd.strip_height_above_pivot_m])
        heave = tree.link(
            JT.PrismaticZ,
            frame["head"],
            top - [0.0, 0.0, compression_m],
            0.0,
            [0, 0, 0],
            np.zeros((3, 3)),
        )
        roll = tree.link(JT.RevoluteX, heave, np.zeros(3), hd.strip_mass_kg, np.zeros(3), inertia)
        out.append((heave, roll, top))
    return out


def _add_tree(b: Builder, p: Any, variant: str) -> list[ContactPoint]:
    """The probe's tree, its closures and forces per ``variant``; the strips' contact points."""
    exu, ii = b.exu, b.ii
    hd, st = p.head, static_state(p, b.run.speed_kmh)
    tree = _Tree()
    frame = _frame_tree(b, p, tree)
    strips = _strip_links(b, p, tree, frame, st.suspension_compression_m)
    n = len(tree.types)
    forces = [[0.0, 0.0, 0.0] for _ in range(n)]
    forces[frame["head"]] = [0.0, 0.0, st.uplift_force_N - hd.mass_kg * GRAVITY_M_PER_S2]
    for _, roll, _ in strips:
        forces[roll] = [0.0, 0.0, -hd.strip_mass_kg * GRAVITY_M_PER_S2]
    node = b.mbs.AddNode(
        ii.NodeGenericODE2(
            referenceCoordinates=[0.0] * n,
            initialCoordinates=[0.0] * n,
            initialCoordinates_t=[0.0] * n,
            numberOfODE2Coordinates=n,
        )
    )
    item = b.mbs.AddObject(
        ii.ObjectKinematicTree(
            nodeNumber=node,
            jointTypes=tree.types,
            linkParents=tree.parents,
            jointTransformations=exu.Matrix3DList([np.eye(3)] * n),
            jointOffsets=exu.Vector3DList(tree.offsets),
            linkInertiasCOM=exu.Matrix3DList(tree.inertias),
            linkCOMs=exu.Vector3DList(tree.coms),
            linkMasses=tree.masses,
            linkForces=exu.Vector3DList(forces),
            jointPControlVector=_head_holding_stiffness(b, p, frame["lower"], n),
            jointDControlVector=[0.0] * n,
            jointPositionOffsetVector=[0.0] * n,
            jointVelocityOffsetVector=[0.0] * n,
        )
    )

    def marker(link: int, local: Any) -> Any:
        return b.mbs.AddMarker(
            ii.MarkerKinematicTreeRigid(
                objectNumber=item, linkNumber=link, localPosition=[float(v) for v in local]
            )
        )

    f = frame
    if variant != "tree_bare":
        for l0, p0, l1, p1 in (
            (f["rod"], f["D"] - f["A2"], f["upper"], f["D"] - f["B"]),
            (f["link"], f["H"] - f["G"], f["head"], f["H"] - f["E"]),
        ):
            b.mbs.AddObject(
                ii.ObjectJointSpherical(
                    markerNumbers=[marker(l0, p0), marker(l1, p1)], constrainedAxes=[1, 0, 1]
                )
            )
    if variant == "tree_markers":
        _marker_springs(b, p, marker, frame, strips)
    elif variant == "tree_forces":
        _joint_forces(b, p, item, n, frame, strips, st.suspension_compression_m)
    contacts = []
    for name, (heave, _, top) in zip(STRIPS, strips, strict=True):
        coordinate = b.mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=node, coordinate=heave))
        contacts.append(
            ContactPoint(
                name=name,
                x0_m=float(top[0]),
                marker=coordinate,
                position=(float(top[0]), 0.0, 0.0),
                static_force_N=st.contact_force_per_strip_N,
            )
        )
    return contacts


def _marker_springs(b: Builder, p: Any, marker: Any, frame: dict[str, Any], strips: list) -> None:
    """Suspensions and frame damper as distance connectors on tree markers (symbolic laws)."""
    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    fr, hd, hs, ii = p.frame, p.head, p.head_suspension, b.ii
    m = math_namespace("symbolic")

    def symbolic(law: Any) -> Any:
        def uf(mbs: Any, t: Any, i: Any, dl: Any, dl_t: Any, k: Any, d: Any, f0: Any) -> Any:
            return law(dl, dl_t)

        s = CreateSymbolicUserFunction(
            b.mbs, uf, "springForceUserFunction", itemTypeName="ObjectConnectorSpringDamper"
        )
        b.keep_alive.append(s)
        return s

    suspension = symbolic(lambda dl, dl_t: suspension_force(m, dl, dl_t, hs))
    damper = symbolic(lambda dl, dl_t: frame_force(m, dl_t, fr))
    y = hd.suspension_lateral_offset_m
    for _, roll, top in strips:
        for side in (y, -y):
            ends = [
                marker(frame["head"], top + np.array([0.0, side, ANCHOR_M])),
                marker(roll, [0, side, 0]),
            ]
            b.mbs.AddObject(
                ii.ObjectConnectorSpringDamper(
                    markerNumbers=ends, referenceLength=ANCHOR_M, springForceUserFunction=suspension
                )
            )
    r, A, B = fr.damper_lever_arm_m, frame["A"], frame["B"]
    u1 = (B - A) / np.linalg.norm(B - A)
    tangent = np.array([-u1[2], 0.0, u1[0]])
    anchor = b.mbs.AddMarker(
        ii.MarkerBodyPosition(
            bodyNumber=b.ground, localPosition=list(A + r * u1 - ANCHOR_M * tangent)
        )
    )
    b.mbs.AddObject(
        ii.ObjectConnectorSpringDamper(
            markerNumbers=[anchor, marker(frame["lower"], r * u1)],
            referenceLength=ANCHOR_M,
            springForceUserFunction=damper,
        )
    )


def _joint_forces(
    b: Builder, p: Any, item: Any, n: int, frame: dict[str, Any], strips: list, compression_m: float
) -> None:
    """Suspensions (end rise u = z + y sin φ) and frame damper (stroke r sin δ) in joint space."""
    fr, hs = p.frame, p.head_suspension
    r, y, lower = fr.damper_lever_arm_m, p.head.suspension_lateral_offset_m, frame["lower"]
    links = [(heave, roll) for heave, roll, _ in strips]

    def force(mbs: Any, t: float, i: Any, q: Any, q_t: Any) -> np.ndarray:
        out = np.zeros(n)
        c = math.cos(q[lower])
        out[lower] = frame_force(PYTHON_MATH, -r * c * q_t[lower], fr) * r * c
        for heave, roll in links:
            cr, sr = math.cos(q[roll]), math.sin(q[roll])
            for side in (y, -y):
                rate = -(q_t[heave] + side * cr * q_t[roll])
                f = suspension_force(PYTHON_MATH, compression_m - q[heave] - side * sr, rate, hs)
                out[heave] += f
                out[roll] += side * cr * f
        return out

    b.keep_alive.append(force)
    b.mbs.SetObjectParameter(item, "forceUserFunction", force)


def _build(params: Any, run: RunConditions, variant: str) -> BuiltModel:
    """The project's model (``full``/``reduced``) or the probe's tree on the lumped line
    (the WBL88 kind's builder swapped for the tree's while :func:`build_model` runs)."""
    if variant in ("full", "reduced"):
        return build_model(params, dataclasses.replace(run, configuration=variant))

    def add(
        b: Builder, groups: dict[str, Any], head_offsets_m: tuple[float, ...]
    ) -> tuple[list[ContactPoint], Any]:
        return _add_tree(b, params, variant), lambda series: {}

    kind = dataclasses.replace(PANTOGRAPH_KINDS[params.pantograph_kind], add=add)
    with mock.patch.dict(PANTOGRAPH_KINDS, {params.pantograph_kind: kind}):
        return build_model(params, run)


def _run(params: Any, run: RunConditions, name: str) -> dict[str, float]:
    """CPU time per simulated second, coordinates and solver statistics of one run."""
    exu = load_exudyn()
    variant, jacobian_every_step = VARIANTS[name]
    start = time.process_time()
    model = _build(params, run, variant)
    data = model.mbs.systemData
    ode2, ae = len(data.GetODE2Coordinates()), len(data.GetAECoordinates())
    settings = solver_settings(run, end_time_s(model), model)
    settings.timeIntegration.newton.modifiedNewtonJacUpdatePerStep = jacobian_every_step
    solver = exu.MainSolverImplicitSecondOrder()
    try:
        if not solver.SolveSystem(model.mbs, settings):
            raise RuntimeError(f"{name}: solver failed")
        cpu = time.process_time() - start
        it = solver.it
        return {
            "ms": 1e3 * cpu / settings.timeIntegration.endTime,
            "ode2": ode2,
            "ae": ae,
            "its": it.newtonStepsCount / it.currentStepIndex,
            "jac": it.newtonJacobiCount,
            "us_per_it": 1e6 * cpu / it.newtonStepsCount,
        }
    finally:
        model.reset()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="runs per variant (median)")
    parser.add_argument("--spans", type=int, default=12, help="spans simulated")
    args = parser.parse_args()
    params = load_parameter_set("larsson_drugge_table1")
    run = RunConditions(speed_kmh=SPEED_KMH, n_spans=args.spans)
    runs: dict[str, list[dict[str, float]]] = {v: [] for v in VARIANTS}
    for _ in range(args.repeats):  # interleaved, so a load change hits every variant alike
        for name in VARIANTS:
            runs[name].append(_run(params, run, name))
    print(
        f"Table 1, {args.spans} spans, {SPEED_KMH:g} km/h, default run conditions; medians of "
        f"{args.repeats} runs; CPU per Newton iteration includes build and output"
    )
    print(
        f"{'variant':<13} {'ODE2':>4} {'AE':>3} {'CPU ms/sim s':>12} {'full/variant':>12} "
        f"{'its/step':>8} {'jac':>4} {'CPU us/it':>9}"
    )
    full = statistics.median(r["ms"] for r in runs["full"])
    for variant, rows in runs.items():
        med = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
        print(
            f"{variant:<13} {med['ode2']:4.0f} {med['ae']:3.0f} {med['ms']:12.1f} "
            f"{full / med['ms']:12.2f} {med['its']:8.2f} {med['jac']:4.0f} {med['us_per_it']:9.1f}"
        )


if __name__ == "__main__":
    main()
