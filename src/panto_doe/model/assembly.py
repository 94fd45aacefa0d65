"""Assemble one system: a pantograph kind and a catenary kind, joined at contact points.

``build_model(parameters, run)``: the parameter set names the pantograph
(:data:`PANTOGRAPH_KINDS`: ``wbl88`` 3D rigid-body model, ``lumped_mass`` reference model)
and the catenary (``catenary.model``: ``lumped`` or ``fe``); the pantograph adds its bodies
and returns its contact points, the catenary adds itself under them. The head centre of the
leading pantograph starts at the catenary's start position; trailing pantographs
(``run.trailing_pantographs_m``) follow at the given distances.

The run ends once the statistics have what they read (:func:`window_travel_m`): the last
contact point past the evaluation window ``run.eval_spans``, plus the tail its filter and the
catenary's window metrics read after it — or at the end of the line, whichever comes first.
The state inside the window depends only on the motion before it, so the spans after the
window, which are still built (the FE line's waves reflect from them), need not be run.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from panto_doe.model.builder import Builder
from panto_doe.model.catenary import CATENARY_KINDS
from panto_doe.model.interface import ColumnReader, ContactPoint
from panto_doe.model.pantograph import PANTOGRAPH_KINDS
from panto_doe.model.parameters import Parameters
from panto_doe.model.run import FORCE_BACKENDS, RunConditions


class SensorSeries:
    """``series(name)``: a sensor's stored data ``[t, values...]``; ``series.has(name)``."""

    def __init__(self, mbs: Any, sensors: dict[str, Any]) -> None:
        self._mbs, self._sensors = mbs, sensors

    def __call__(self, name: str) -> np.ndarray:
        return np.asarray(self._mbs.GetSensorStoredData(self._sensors[name]))

    def has(self, name: str) -> bool:
        return name in self._sensors


@dataclass
class BuiltModel:
    """An assembled Exudyn system plus what simulate() and figure() need from it."""

    SC: Any
    mbs: Any
    parameters: Parameters
    run: RunConditions
    force_backend: str
    contacts: list[ContactPoint]
    start_position_m: float
    #: Distance the leading head centre travels in the run (the window and its tail, or the
    #: line); ``line_travel_m`` the distance to the line's end.
    travel_m: float
    line_travel_m: float
    column_readers: list[ColumnReader]
    sensors: dict[str, Any] = field(default_factory=dict)
    drawing: dict[str, Any] = field(default_factory=dict)
    keep_alive: list[Any] = field(default_factory=list)
    deadline_s: list[float] = field(default_factory=lambda: [math.inf])
    deadline_hit: list[bool] = field(default_factory=lambda: [False])

    @property
    def geometry(self) -> Any:
        """The WBL88 frame geometry (None for other pantographs or the reduced model)."""
        return self.drawing.get("geometry")

    def degrees_of_freedom(self) -> dict[str, Any]:
        """Exudyn's DOF analysis (``redundantConstraints`` must be 0)."""
        from exudyn.solver import ComputeSystemDegreeOfFreedom

        return ComputeSystemDegreeOfFreedom(self.mbs)

    def columns(self) -> dict[str, np.ndarray]:
        """Every component's time-series columns, from the stored sensor data."""
        series = SensorSeries(self.mbs, self.sensors)
        out: dict[str, np.ndarray] = {}
        for reader in self.column_readers:
            out.update(reader(series))
        return out

    def reset(self) -> None:
        """Free the Exudyn system (SC.Reset(): dropped symbolic systems leak otherwise)."""
        self.SC.Reset()
        self.keep_alive.clear()


#: Decay time constants of the statistics' low-pass the run goes on past the window: the
#: zero-phase filter's backward pass starts at the record's end, and its start-up transient
#: decays as exp(−ζ ω_c t) (2nd-order Butterworth: ζ ω_c = ω_c/√2); after 20 time constants
#: e^−20 ≈ 2e-9 of it is left in the window's last sample (0.23 s at a 20 Hz corner).
FILTER_TAIL_TIME_CONSTANTS = 20.0


def window_travel_m(
    parameters: Parameters, run: RunConditions, start_m: float, behind_m: float
) -> float:
    """Distance the leading head centre travels until the statistics have what they read.

    The last contact point (``behind_m`` behind the leading head centre: the rear strip of
    the last pantograph) reaches the window's end ``run.eval_spans[1]`` spans, then runs on
    by the catenary kind's
    ``tail_after_window_m`` and by :data:`FILTER_TAIL_TIME_CONSTANTS` of the low-pass.
    """
    kind = CATENARY_KINDS[parameters.catenary_kind]
    corner_hz = run.lowpass_hz
    decay_s = math.sqrt(2.0) / (2.0 * math.pi * corner_hz) if corner_hz > 0 else 0.0
    filter_tail_s = FILTER_TAIL_TIME_CONSTANTS * decay_s
    tail_m = max(kind.tail_after_window_m(parameters.catenary), run.speed_m_per_s * filter_tail_s)
    window_end_m = run.eval_spans[1] * parameters.catenary.span_length_m
    return window_end_m + behind_m + tail_m - start_m


def _shift(contacts: list[ContactPoint], dx_m: float) -> list[ContactPoint]:
    return [dataclasses.replace(c, x0_m=c.x0_m + dx_m) for c in contacts]


def build_model(
    parameters: Parameters, run: RunConditions, force_backend: str | None = None
) -> BuiltModel:
    """Build and assemble the Exudyn system for ``parameters`` and ``run``.

    Parameters
    ----------
    parameters : Parameters
        Parameter set (see :mod:`panto_doe.model.parameters`).
    run : RunConditions
        Speed, configuration (``full``/``reduced``), solver settings; a run without a step
        takes the one verified for the catenary kind and the band its line carries
        (:meth:`RunConditions.resolved`, ``CatenaryKind.step_band_hz``), and the model keeps
        the resolved conditions.
    force_backend : {"symbolic", "python", "linear"}, optional
        Overrides ``run.force_backend``.

    Returns
    -------
    BuiltModel
        Call :meth:`BuiltModel.reset` when done (memory, tests/model/test_memory.py).
    """
    backend = force_backend or run.force_backend
    if backend not in FORCE_BACKENDS:
        raise ValueError(f"unknown force backend {backend!r}")
    kind = CATENARY_KINDS[parameters.catenary_kind]
    run = run.resolved(kind.name, kind.step_band_hz(run.lowpass_hz, run.trailing_pantographs_m))
    b = Builder(run, backend)
    offsets = (0.0, *(-float(d) for d in run.trailing_pantographs_m))
    pantograph = PANTOGRAPH_KINDS[parameters.pantograph_kind]
    groups = {name: parameters.groups[name] for name in pantograph.groups}
    contacts, columns = pantograph.add(b, groups, offsets)
    behind = max(0.0, *(-c.x0_m for c in contacts))
    start = kind.start_position_m(parameters.catenary, behind)
    contacts = _shift(contacts, start)
    catenary_columns = kind.add(b, parameters.catenary, contacts)
    line_m = kind.travel_m(parameters.catenary, run.n_spans, behind)
    model = BuiltModel(
        SC=b.SC,
        mbs=b.mbs,
        parameters=parameters,
        run=run,
        force_backend=backend,
        contacts=contacts,
        start_position_m=start,
        travel_m=min(line_m, window_travel_m(parameters, run, start, behind)),
        line_travel_m=line_m,
        column_readers=[catenary_columns, columns],
        sensors=b.sensors,
        drawing=b.drawing,
        keep_alive=b.keep_alive,
    )
    _install_prestep(b, model)
    b.mbs.Assemble()
    return model


def _install_prestep(b: Builder, model: BuiltModel) -> None:
    """One PreStep function: the components' actions, then the wall-time guard."""
    actions = b.prestep_actions
    deadline = model.deadline_s

    def prestep(mbs: Any, t: float) -> bool:
        for action in actions:
            action(t)
        if time.perf_counter() > deadline[0]:
            model.deadline_hit[0] = True
            return False
        return True

    b.mbs.SetPreStepUserFunction(prestep)
    model.keep_alive.append(prestep)
