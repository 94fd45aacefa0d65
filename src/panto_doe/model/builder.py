"""The Exudyn system builder shared by the pantograph and catenary components.

One :class:`Builder` per build holds the system container, the ground, the user-function
factory (symbolic / Python / linear backends of the force laws in
:mod:`panto_doe.model.forces`), the sensors, the PreStep actions and the drawing record.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from panto_doe.model.exudyn_loader import load_exudyn
from panto_doe.model.forces import math_namespace

if TYPE_CHECKING:
    from panto_doe.model.run import RunConditions

GRAVITY_M_PER_S2 = 9.81


class Builder:
    """Adds items to one Exudyn system; one instance per build (pantograph and catenary).

    It holds the run conditions and the force backend, no parameters: each component is
    handed its own parameter block.
    """

    def __init__(self, run: RunConditions, force_backend: str) -> None:
        exu = load_exudyn()
        from exudyn import itemInterface as ii

        self.exu, self.ii = exu, ii
        self.run, self.backend = run, force_backend
        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        self.node_type = getattr(exu.NodeType, run.rotation_node)
        self.ground = self.mbs.AddObject(ii.ObjectGround())
        ground_node = self.mbs.AddNode(ii.NodePointGround())
        self.ground_coordinate = self.mbs.AddMarker(
            ii.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0)
        )
        self.keep_alive: list[Any] = []
        self.prestep_actions: list[Callable[[float], None]] = []
        self.sensors: dict[str, Any] = {}
        self.drawing: dict[str, Any] = {
            "bodies": {},
            "joints": [],
            "suspensions": [],
            "contacts": [],
            "line": {},
        }

    # -- user functions -------------------------------------------------------------------
    def coordinate_law(self, law: Callable[..., Any], *, scaled: bool = False) -> Any:
        """User function ``f(t, u, v, offset)`` for a CoordinateSpringDamper (or None: linear).

        ``scaled``: the law is ``f(t, u, v, k, offset)``, ``k`` the connector's stiffness
        parameter (which, like the offset, a PreStep action may change during a run).
        """
        if self.backend == "linear":
            return 0
        m = math_namespace(self.backend)

        def uf(mbs: Any, t: Any, item: Any, u: Any, v: Any, k: Any, d: Any, offset: Any) -> Any:
            return law(m, t, u, v, k, offset) if scaled else law(m, t, u, v, offset)

        if self.backend == "python":
            return uf
        from exudyn.advancedUtilities import CreateSymbolicUserFunction

        symbolic = CreateSymbolicUserFunction(
            self.mbs,
            uf,
            "springForceUserFunction",
            itemTypeName="ObjectConnectorCoordinateSpringDamper",
        )
        self.keep_alive.append(symbolic)
        return symbolic

    def coordinate_connector(
        self,
        markers: list[Any],
        law: Any,
        *,
        stiffness: float,
        damping: float,
        offset: float,
        scaled: bool = False,
    ) -> Any:
        return self.mbs.AddObject(
            self.ii.ObjectConnectorCoordinateSpringDamper(
                markerNumbers=markers,
                stiffness=stiffness,
                damping=damping,
                offset=offset,
                springForceUserFunction=self.coordinate_law(law, scaled=scaled),
            )
        )

    def relative_coordinate(
        self, body0: Any, body1: Any, local0: np.ndarray, local1: np.ndarray, axis0: np.ndarray
    ) -> Any:
        return self.mbs.AddMarker(
            self.ii.MarkerBodiesRelativeTranslationCoordinate(
                bodyNumbers=[body0, body1],
                localPosition0=list(map(float, local0)),
                localPosition1=list(map(float, local1)),
                axis0=list(map(float, axis0)),
            )
        )

    def sensor_object(self, name: str, item: Any, output: str) -> None:
        self.sensors[name] = self.mbs.AddSensor(
            self.ii.SensorObject(
                objectNumber=item,
                outputVariableType=getattr(self.exu.OutputVariableType, output),
                storeInternal=True,
                writeToFile=False,
            )
        )

    def sensor_body(self, name: str, body: Any, output: str = "Position") -> None:
        """Record a body's reference point's ``output`` (Exudyn OutputVariableType: its
        global position, velocity or acceleration) every output step as sensor ``name``."""
        self.sensors[name] = self.mbs.AddSensor(
            self.ii.SensorBody(
                bodyNumber=body,
                outputVariableType=getattr(self.exu.OutputVariableType, output),
                storeInternal=True,
                writeToFile=False,
            )
        )

    def sensor_node(self, name: str, node: Any) -> None:
        """Record a node's coordinates every output step as sensor ``name``."""
        self.sensors[name] = self.mbs.AddSensor(
            self.ii.SensorNode(
                nodeNumber=node,
                outputVariableType=self.exu.OutputVariableType.Coordinates,
                storeInternal=True,
                writeToFile=False,
            )
        )

    # -- bodies ---------------------------------------------------------------------------
    def rigid_body(
        self,
        name: str,
        position: np.ndarray,
        rotation: np.ndarray,
        mass: float,
        inertia: np.ndarray,
        *,
        gravity: bool,
        extent: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Any:
        from exudyn.utilities import RigidBodyInertia

        body = self.mbs.CreateRigidBody(
            name=name,
            referencePosition=list(map(float, position)),
            referenceRotationMatrix=rotation.tolist(),
            inertia=RigidBodyInertia(mass=mass, inertiaTensor=inertia),
            gravity=[0.0, 0.0, -GRAVITY_M_PER_S2] if gravity else [0.0, 0.0, 0.0],
            nodeType=self.node_type,
            show=False,
        )
        self.drawing["bodies"][name] = {
            "position": np.asarray(position, float),
            "rotation": rotation,
            "extent": extent,
        }
        return body

    def joint(self, kind: str, bodies: list[Any], position: np.ndarray, **kwargs: Any) -> Any:
        create = {
            "revolute": self.mbs.CreateRevoluteJoint,
            "spherical": self.mbs.CreateSphericalJoint,
            "generic": self.mbs.CreateGenericJoint,
        }[kind]
        self.drawing["joints"].append({"kind": kind, "position": np.asarray(position, float)})
        return create(itemNumbers=bodies, position=list(map(float, position)), show=False, **kwargs)
