"""The contracts of the model's kinds: what a pantograph kind and a catenary kind declare.

A kind is one module that declares a ``KIND`` (:class:`PantographKind` in
:mod:`panto_doe.model.pantograph`, :class:`CatenaryKind` in :mod:`panto_doe.model.catenary`)
and one line in its package's registry. Each kind is handed its own parameter block. The
pantograph adds its bodies and returns one :class:`ContactPoint` per collector strip; the
catenary adds itself under those points; both return a :data:`ColumnReader` of their
time-series columns. A leaf: it imports nothing of the model.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class ContactPoint:
    """Where one collector strip touches the line.

    Attributes
    ----------
    name : str
        Column stem, e.g. ``front`` (``contact_force_front_N``).
    x0_m : float
        Position along the line at t = 0 [m]; it moves at the train speed.
    marker : int
        Exudyn coordinate marker whose value is the contact point's absolute height [m].
    position : tuple of float
        (x, y, z) of the contact point in the built (initial) state [m]; z is the value of
        ``marker`` there (x, y are for drawings).
    static_force_N : float
        Static contact force of the pantograph at this point [N].
    set_lateral : callable or None
        ``set_lateral(y_m)`` moves the contact point laterally on the strip (stagger);
        None for a pantograph without lateral extent.
    head_offset_m : float
        Position of this point's pantograph (head centre) relative to the leading one [m],
        0 or negative: its statistics are taken while its own head is in the window.
    """

    name: str
    x0_m: float
    marker: int
    position: tuple[float, float, float]
    static_force_N: float
    set_lateral: Callable[[float], None] | None = None
    head_offset_m: float = 0.0


ColumnReader = Callable[[Callable[[str], Any]], dict[str, Any]]


def band_read(lowpass_hz: float, trailing_pantographs_m: tuple[float, ...]) -> float:
    """A line that carries the band the run reads: its step is verified for that band."""
    return lowpass_hz


@dataclass(frozen=True)
class CatenaryKind:
    """What a catenary kind declares (one instance per kind module, named ``KIND``).

    Attributes
    ----------
    name : str
        The ``catenary.model`` value.
    parameters : type
        Frozen dataclass of the kind's parameter block.
    check : callable
        ``check(params) -> list[(field, value, allowed)]``: cross-field problems.
    start_position_m : callable
        ``start_position_m(params, behind_m)``: head-centre position at t = 0, for contact
        points reaching ``behind_m`` behind the head centre.
    travel_m : callable
        ``travel_m(params, n_spans, behind_m)``: distance the head centre travels.
    add : callable
        ``add(builder, params, contacts) -> ColumnReader``: adds the catenary to the system;
        the reader returns ``time_s``, ``contact_force_{name}_N`` and the kind's columns.
    tail_after_window_m : callable
        ``tail_after_window_m(params)``: how far past the evaluation window the last contact
        point must run for the kind's own window metrics (0: none read after the window).
    step_band_hz : callable
        ``step_band_hz(lowpass_hz, trailing_pantographs_m)``: the band [Hz] whose verified
        step a run on the line takes by default (:mod:`panto_doe.model.time_steps`; 0: the
        unfiltered row); the band read (:func:`band_read`) unless the line carries more.
    """

    name: str
    parameters: type
    check: Callable[[Any], list[tuple[str, Any, str]]]
    start_position_m: Callable[[Any, float], float]
    travel_m: Callable[[Any, int, float], float]
    add: Callable[[Any, Any, list[ContactPoint]], ColumnReader]
    tail_after_window_m: Callable[[Any], float]
    step_band_hz: Callable[[float, tuple[float, ...]], float] = band_read


@dataclass(frozen=True)
class PantographKind:
    """What a pantograph kind declares (``KIND`` of its module).

    Attributes
    ----------
    name : str
        The kind's name (``Parameters.pantograph_kind``).
    groups : dict
        Its parameter groups: group name → frozen dataclass.
    add : callable
        ``add(builder, groups, head_offsets_m) -> (contact points, ColumnReader)``: one
        pantograph per head-centre offset along the line; ``groups`` holds the kind's own
        groups only, by name (instances of :attr:`groups`).
    """

    name: str
    groups: dict[str, type]
    add: Callable[[Any, dict[str, Any], tuple[float, ...]], tuple[list[ContactPoint], ColumnReader]]
