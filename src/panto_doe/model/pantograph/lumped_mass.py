"""Lumped-mass pantograph: masses in series on springs and dampers (EN 50318-type models).

Mass 1 is the head (the contact point), mass n the frame; spring/damper i joins mass i to
mass i + 1, the last one joins mass n to the ground. The static force acts upwards on the
lowest mass (as the raising device does), plus an optional aerodynamic uplift c v² there.
Gravity is not modelled: the model describes motion about the static equilibrium, whose
weights the raising device carries (the usual form of these reference models, e.g. EN 50318).

Static state (the initial state): the contact force equals the static force, every spring
between two masses is compressed by it, and the ground spring's rest position is the built
position of mass n (at the static height it carries nothing, so the static force is the
force at that height). Column: ``head_height_m`` (the head mass).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from panto_doe.model.fields import any_sign, nonneg_list, positive, positive_list
from panto_doe.model.interface import ColumnReader, ContactPoint, PantographKind

if TYPE_CHECKING:
    from panto_doe.model.builder import Builder

GROUP = "lumped_pantograph"  # the kind's parameter group
LEVEL_SPACING_M = 0.5  # drawing only: built heights of the masses below the head


@dataclass(frozen=True)
class LumpedMassPantograph:
    """Parameters of the ``lumped_pantograph`` group (lists ordered head first)."""

    masses_kg: tuple[float, ...] = positive_list()
    stiffnesses_N_per_m: tuple[float, ...] = nonneg_list()
    dampings_Ns_per_m: tuple[float, ...] = nonneg_list()
    static_force_N: float = positive()
    aero_uplift_coefficient_N_per_kmh2: float = any_sign()


def check(p: LumpedMassPantograph) -> list[tuple[str, Any, str]]:
    """Cross-field problems: the three lists must be equally long."""
    n = len(p.masses_kg)
    return [
        (name, getattr(p, name), f"a list of {n} values (one per mass)")
        for name in ("stiffnesses_N_per_m", "dampings_Ns_per_m")
        if len(getattr(p, name)) != n
    ]


def contact_force_N(p: LumpedMassPantograph, speed_kmh: float) -> float:
    """Static contact force [N]: static force plus aerodynamic uplift."""
    return p.static_force_N + p.aero_uplift_coefficient_N_per_kmh2 * speed_kmh**2


def add(
    b: Builder, groups: dict[str, Any], x_offsets_m: tuple[float, ...]
) -> tuple[list[ContactPoint], ColumnReader]:
    """Build one pantograph per ``x_offsets_m`` entry (head-centre offsets along the line);
    ``groups``: the kind's one group, ``lumped_pantograph``."""
    p: LumpedMassPantograph = groups[GROUP]
    force = contact_force_N(p, b.run.speed_kmh)
    contacts = []
    for index, x0 in enumerate(x_offsets_m):
        name = "head" if len(x_offsets_m) == 1 else f"p{index + 1}_head"
        contacts.append(_add_one(b, p, name, x0, force))
    names = [c.name for c in contacts]

    def columns(series: Any) -> dict[str, Any]:
        return {f"{n}_height_m": series(f"{n}_height")[:, 1] for n in names}

    return contacts, columns


def _add_one(
    b: Builder, p: LumpedMassPantograph, name: str, x0_m: float, force_N: float
) -> ContactPoint:
    markers = []
    for i, mass in enumerate(p.masses_kg):
        z = -LEVEL_SPACING_M * i
        node = b.mbs.AddNode(b.ii.Node1D(referenceCoordinates=[0.0], initialCoordinates=[z]))
        b.mbs.AddObject(b.ii.ObjectMass1D(nodeNumber=node, mass=mass))
        markers.append(b.mbs.AddMarker(b.ii.MarkerNodeCoordinate(nodeNumber=node, coordinate=0)))
        if i == 0:
            b.sensor_node(f"{name}_height", node)
    below = [*markers[1:], b.ground_coordinate]
    for i, (k, c) in enumerate(zip(p.stiffnesses_N_per_m, p.dampings_Ns_per_m, strict=True)):
        last = i == len(markers) - 1
        # f = k (u_upper − u_lower − offset): compressed by the static force between masses
        # ground spring: rest at the built height; between masses: the built gap (one level)
        # plus the compression that carries the static force
        offset = -LEVEL_SPACING_M * i if last else LEVEL_SPACING_M + (force_N / k if k > 0 else 0.0)
        b.mbs.AddObject(
            b.ii.ObjectConnectorCoordinateSpringDamper(
                markerNumbers=[below[i], markers[i]], stiffness=k, damping=c, offset=offset
            )
        )
    b.mbs.AddLoad(b.ii.LoadCoordinate(markerNumber=markers[-1], load=force_N))
    return ContactPoint(
        name=name,
        x0_m=x0_m,
        marker=markers[0],
        position=(x0_m, 0.0, 0.0),
        static_force_N=force_N,
        head_offset_m=x0_m,
    )


KIND = PantographKind(name="lumped_mass", groups={GROUP: LumpedMassPantograph}, add=add)
