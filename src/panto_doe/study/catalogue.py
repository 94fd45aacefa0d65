"""``panto-doe list``: what a study file may name, read from the registries that define it.

Each listing is a header and rows of text: the shipped studies, parameter sets and example
experiments (their files, through :mod:`panto_doe.resources`), the design types
(:data:`~panto_doe.doe.designs.registry.DESIGN_TYPES`), the responses
(:data:`~panto_doe.model.metrics.METRIC_NAMES`) and every dotted parameter path of a set with
its unit, value and source. The candidate effects of the discrepancy workflow are listed by
:func:`panto_doe.discrepancy.candidates.effect_rows`.
"""

from __future__ import annotations

from pathlib import Path

from panto_doe.doe.designs.registry import DESIGN_TYPES
from panto_doe.errors import InputError
from panto_doe.model.metrics import METRIC_NAMES, metric_description
from panto_doe.model.parameters import list_parameter_sets, load_parameter_set
from panto_doe.resources import (
    DEFAULT_PARAMETER_SET,
    parameter_set_dir,
    shipped_experiments,
    shipped_studies,
)
from panto_doe.units import unit_of
from panto_doe.yamlsource import load_yaml

Rows = tuple[tuple[str, ...], list[tuple[str, ...]]]


def _description(path: Path) -> str:
    """The ``description:`` of a shipped YAML file on one line ('' when it has none)."""
    data = load_yaml(path).data
    text = data.get("description", "") if isinstance(data, dict) else ""
    return " ".join(str(text).split())


def studies() -> Rows:
    """Shipped studies: name, design type, description."""
    rows = []
    for name, path in shipped_studies().items():
        data = load_yaml(path).data
        design = data.get("design", {}).get("type", "") if isinstance(data, dict) else ""
        rows.append((name, str(design), _description(path)))
    return ("study", "design", "description"), rows


def parameter_sets() -> Rows:
    """Shipped parameter sets: name, description."""
    folder = parameter_set_dir()
    rows = [(name, _description(folder / f"{name}.yaml")) for name in list_parameter_sets()]
    return ("parameter set", "description"), rows


def experiments() -> Rows:
    """Shipped example experiments of the discrepancy workflow: name, kind, description."""
    rows = []
    for name, path in shipped_experiments().items():
        data = load_yaml(path).data
        kind = data.get("kind", "") if isinstance(data, dict) else ""
        rows.append((name, str(kind), _description(path)))
    return ("experiment", "kind", "description"), rows


def designs() -> Rows:
    """Design types: name, the analyses that fit it (default first), its options."""
    rows = []
    for name, kind in DESIGN_TYPES.items():
        options = ", ".join(kind.options.model_fields) or "(none)"
        rows.append((name, ", ".join(kind.analyses), options))
    return ("design type", "analyses (default first)", "options"), rows


def responses() -> Rows:
    """Responses a study may name: name, unit, what it is. The trailing pantographs'
    ``p1_``…``p4_`` signals are summarised in one row each for the first pantograph."""
    rows = [
        (name, unit_of(name), metric_description(name))
        for name in METRIC_NAMES
        if not (name[:1] == "p" and name[1:2].isdigit() and not name.startswith("p1_"))
    ]
    note = ("p2_… p4_", "", "the same for the 2nd–4th pantograph (run.trailing_pantographs_m)")
    return ("response", "unit", "description"), [*rows, note]


def _value_text(value: object) -> str:
    if isinstance(value, tuple):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def parameters(set_name: str | None) -> Rows:
    """Every dotted path of a parameter set (name or YAML path; default the default set)
    with its unit, value and source: what ``--set PATH=VALUE`` and ``factors: path:`` take."""
    parameters_ = load_parameter_set(set_name or DEFAULT_PARAMETER_SET)
    rows = [
        (path, unit_of(path), _value_text(value), parameters_.source(path))
        for path, value in parameters_.to_dict().items()
    ]
    return ("path", "unit", "value", "source"), rows


#: ``panto-doe list WHAT``: the listings of this module (effects are the discrepancy's).
LISTINGS = {
    "studies": studies,
    "parameter-sets": parameter_sets,
    "experiments": experiments,
    "designs": designs,
    "responses": responses,
}


def listing(what: str, set_name: str | None = None) -> Rows:
    """The listing ``what`` (one of :data:`LISTINGS` or ``parameters``)."""
    if what == "parameters":
        return parameters(set_name)
    if set_name is not None:
        raise InputError(
            "only 'panto-doe list parameters' takes a parameter set",
            field="SET",
            value=set_name,
            allowed=f"panto-doe list {what} (no argument)",
        )
    return LISTINGS[what]()
