"""Head-suspension test rig in Exudyn (discrepancy kinds ``free_decay``, ``force_displacement``).

Rig definition (kept exactly so that data from other tools can be analysed)
-------------------------------------------------------------------------------------
A moving mass ``mass_kg`` sits on one head suspension, vertical. Compression ``z`` [m] is
counted from the preloaded top position (z ≥ 0; z < 0 is blocked by a stiff top stop). The
suspension force is the project's law :func:`panto_doe.model.forces.suspension_force`:
``P + K z`` for z ≤ S, ``P + K S + K_B (z − S)`` beyond S (kink rounded over
``end_stop_smoothing_m``), viscous ``C ż``, Coulomb ``F sign(ż)`` (regularised
``F tanh(ż/v_reg)``), plus the optional hardening ``k3 z³`` and quadratic damping
``c2 ż|ż|``.

- ``free_decay``: the mass is pressed down by a constant force ``static_load_N`` (gravity
  included) and released from rest at ``z = initial_compression_m`` at t = 0:
  ``m z̈ = static_load_N − F_susp(z, ż)``.
- ``force_displacement``: the mass is driven by an imposed, slow displacement ``z(t)``; the
  measured force is the total downward force pressing the suspension,
  ``force_N = F_susp(z, ż) + m z̈`` (the constant load is part of it, so ``static_load_N``
  plays no role; at quasi-static rates ``m z̈`` is negligible).

An ``end_stop_stiffness_N_per_m`` of 0 means "no end stop" (slope K beyond S) and a
``friction_N`` of 0 "no friction", as the experiment files define them.

References
----------
T. Larsson, L. Drugge, "Dynamic behaviour of pantographs due to different wear situations"
(the paper), Fig. 4 (force–displacement loops, free oscillation of a head-suspension subsystem).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from panto_doe.model.exudyn_loader import load_exudyn
from panto_doe.model.forces import PYTHON_MATH, suspension_force
from panto_doe.model.suspension import HeadSuspension

RIG_FIELDS: tuple[str, ...] = ("mass_kg", "static_load_N", "initial_compression_m")


@dataclass(frozen=True)
class RigConditions:
    """Test conditions of the rig: moving mass, constant load, release compression."""

    mass_kg: float
    static_load_N: float
    initial_compression_m: float


class _Rig(NamedTuple):
    exu: Any
    ei: Any
    sc: Any
    mbs: Any
    node: Any
    m_ground: Any
    m_node: Any
    spring: Any
    sim: Any


def _stored_sensor(r: _Rig, sensor_type: Any, variable: str, **item: int) -> int:
    """Add a sensor kept in memory, not in a file (parallel workers would share the file)."""
    output = getattr(r.exu.OutputVariableType, variable)
    return r.mbs.AddSensor(
        sensor_type(storeInternal=True, writeToFile=False, outputVariableType=output, **item)
    )


def _build_rig(
    susp: HeadSuspension, rig: RigConditions, step_s: float, end_time_s: float, rho: float
):
    """Exudyn system: a Mass1D on a coordinate spring-damper carrying the suspension law."""
    exu = load_exudyn()
    import exudyn.itemInterface as ei

    law = susp.law()
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node = mbs.AddNode(
        ei.Node1D(referenceCoordinates=[0.0], initialCoordinates=[rig.initial_compression_m])
    )
    mbs.AddObject(ei.Mass1D(nodeNumber=node, mass=rig.mass_kg))
    m_node = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    ground_node = mbs.AddNode(ei.NodePointGround())
    m_gc = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))

    def spring_force(mbs_, t, item, z, zdot, stiffness, damping, offset):
        return suspension_force(PYTHON_MATH, z, zdot, law)

    spring = mbs.AddObject(
        ei.CoordinateSpringDamper(
            markerNumbers=[m_gc, m_node], springForceUserFunction=spring_force
        )
    )
    sim = exu.SimulationSettings()
    sim.timeIntegration.numberOfSteps = round(end_time_s / step_s)
    sim.timeIntegration.endTime = end_time_s
    sim.timeIntegration.verboseMode = 0
    sim.timeIntegration.newton.relativeTolerance = 1e-10
    sim.timeIntegration.newton.absoluteTolerance = 1e-12
    sim.timeIntegration.generalizedAlpha.spectralRadius = rho
    sim.solution.file.write = False
    sim.solution.sensors.writePeriod = step_s
    return _Rig(exu, ei, sc, mbs, node, m_gc, m_node, spring, sim)


def simulate_free_decay(
    susp: HeadSuspension, rig: RigConditions, time_s: np.ndarray, step_s: float = 1e-4
) -> np.ndarray:
    """Free decay in Exudyn: compression [m] at ``time_s`` (release from rest at t = 0).

    Generalized-α (spectral radius 1, i.e. the trapezoidal rule) with a fixed step
    ``step_s``; the compression is read by a node sensor and interpolated to ``time_s``.
    """
    r = _build_rig(susp, rig, step_s, float(np.max(time_s)) + step_s, 1.0)
    r.mbs.AddLoad(r.ei.LoadCoordinate(markerNumber=r.m_node, load=rig.static_load_N))
    sensor = _stored_sensor(r, r.ei.SensorNode, "Coordinates", nodeNumber=r.node)
    r.mbs.Assemble()
    r.exu.SolveDynamic(r.mbs, r.sim)
    data = r.mbs.GetSensorStoredData(sensor)
    r.sc.Reset()
    return np.interp(time_s, data[:, 0], data[:, 1])


def simulate_force_displacement(
    susp: HeadSuspension,
    rig: RigConditions,
    time_s: np.ndarray,
    displacement_m: np.ndarray,
    step_s: float = 1e-4,
) -> np.ndarray:
    """Imposed displacement in Exudyn: measured force [N] ``F_susp + m z̈`` at ``time_s``.

    The mass coordinate is tied to the (linearly interpolated) imposed ``displacement_m`` by
    a coordinate constraint with an offset user function; the force is the spring-damper's
    force output (the suspension law) plus mass × the node's acceleration.
    """
    t_in = np.asarray(time_s, float)
    z_in = np.asarray(displacement_m, float)
    # spectral radius 0.6: the index-3 constraint's accelerations oscillate undamped at 1.0
    r = _build_rig(
        susp, dataclasses.replace(rig, initial_compression_m=z_in[0]), step_s, float(t_in[-1]), 0.6
    )

    def offset(mbs_, t, item, l_offset):
        return float(np.interp(t, t_in, z_in))

    r.mbs.AddObject(
        r.ei.CoordinateConstraint(markerNumbers=[r.m_ground, r.m_node], offsetUserFunction=offset)
    )
    s_force = _stored_sensor(r, r.ei.SensorObject, "Force", objectNumber=r.spring)
    s_acc = _stored_sensor(r, r.ei.SensorNode, "Coordinates_tt", nodeNumber=r.node)
    r.mbs.Assemble()
    r.exu.SolveDynamic(r.mbs, r.sim)
    force = r.mbs.GetSensorStoredData(s_force)
    acc = r.mbs.GetSensorStoredData(s_acc)
    r.sc.Reset()
    total = force[:, 1] + rig.mass_kg * acc[:, 1]
    return np.interp(t_in, force[:, 0], total)
