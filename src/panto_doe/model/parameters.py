"""Typed, frozen parameter sets of the pantograph–catenary model.

A parameter set is a YAML file ``data/parameter_sets/NAME.yaml`` whose ``parameters`` block
has one mapping per group (``head_suspension``, ``frame``, ``head``, ``catenary``) and one
``{value, source}`` entry per field; the source is a citation (e.g. "Larsson & Drugge Table 1") or
"assumed: <reason>" (see ``data/model_assumptions.md``). Fields carry their unit in the name.
An entry may also name its source class, ``{value, class, source}``, one of
:data:`SOURCE_CLASSES`; a set that classes one entry classes them all (the counts of each
class are then complete, :meth:`Parameters.source_class_counts`).

Public API: :func:`load_parameter_set`, :func:`list_parameter_sets`,
:meth:`Parameters.with_overrides`, :meth:`Parameters.to_dict`, :meth:`Parameters.source`,
:meth:`Parameters.source_class_counts`, :func:`load_table2_ranges`.

References
----------
T. Larsson, L. Drugge, "Dynamic behaviour of pantographs due to different wear
situations", Luleå University of Technology, Tables 1 and 2.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from panto_doe import resources
from panto_doe.errors import InputError, nearest
from panto_doe.model.catenary import CATENARY_KINDS, DEFAULT_KIND
from panto_doe.model.pantograph import PANTOGRAPH_KINDS
from panto_doe.yamlsource import load_yaml

PARAMETER_SET_DIR = resources.parameter_set_dir()
TABLE2_RANGES_FILE = resources.table2_ranges_file()


PANTOGRAPH_GROUPS: dict[str, dict[str, type]] = {
    name: kind.groups for name, kind in PANTOGRAPH_KINDS.items()
}
CATENARY_GROUP = "catenary"
KIND_KEY = "model"  # ``catenary: {model: lumped | fe, ...}`` chooses the catenary kind
CLASS_KEY = "class"  # ``{value, class, source}``: the source class of one entry
#: Source classes, each with what its ``source`` text must give.
SOURCE_CLASSES: dict[str, str] = {
    "standard": "the standard's words, quoted",
    "literature": "a citation",
    "public implementation": "which repository and file",
    "assumed": "'assumed: <reason>'",
}
ASSUMED_PREFIX = "assumed:"
QUOTES = ('"', "“", "'")  # a `standard` source quotes the standard's words
OVERRIDDEN = "override"  # source (and class) of a value set by with_overrides
UNCLASSED = "unclassed"  # count of the values without a class in a partly classed set


def _group_types(pantograph: str, catenary: str) -> dict[str, type]:
    return {**PANTOGRAPH_GROUPS[pantograph], CATENARY_GROUP: CATENARY_KINDS[catenary].parameters}


def _field_specs(group_types: dict[str, type]) -> dict[str, dataclasses.Field[Any]]:
    specs: dict[str, dataclasses.Field[Any]] = {}
    for group, cls in group_types.items():
        for f in dataclasses.fields(cls):
            specs[f"{group}.{f.name}"] = f
    return specs


_FIELDS = _field_specs(_group_types("wbl88", DEFAULT_KIND))
VALID_PATHS: tuple[str, ...] = tuple(_FIELDS)  # the paths of a WBL88 set on the lumped line


def _allowed_text(spec: dataclasses.Field[Any]) -> str:
    if "min" not in spec.metadata:
        return "finite number"
    bound = "> 0" if spec.metadata["strict"] else ">= 0"
    if spec.metadata.get("list"):
        return f"non-empty list of finite numbers {bound}"
    return f"finite number {bound}"


def _check_number(spec: dataclasses.Field[Any], value: Any) -> float | None:
    """The value as float when it is a finite number within the field's bound, else None."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    number = float(value)
    if not math.isfinite(number):
        return None
    if "min" in spec.metadata:
        low = spec.metadata["min"]
        if number <= low if spec.metadata["strict"] else number < low:
            return None
    return number


def _check_value(
    path: str, value: Any, *, file: str | None, specs: dict[str, dataclasses.Field[Any]] = _FIELDS
) -> Any:
    """Validate one parameter value (a number, or a list for list fields) against its bounds."""
    spec = specs[path]
    if spec.metadata.get("list"):
        items = value if isinstance(value, list | tuple) and value else None
        numbers = [_check_number(spec, v) for v in items] if items else [None]
        checked: Any = None if None in numbers else tuple(numbers)
    else:
        checked = _check_number(spec, value)
    if checked is None:
        raise InputError(
            "parameter value out of range or not a number",
            file=file,
            field=path,
            value=value,
            allowed=_allowed_text(spec),
        )
    return checked


def _unknown_path_error(
    path: str, *, file: str | None, valid: tuple[str, ...] = VALID_PATHS
) -> InputError:
    guess = nearest(path, valid)
    hint = f"; did you mean '{guess}'?" if guess else ""
    return InputError(
        f"unknown parameter path{hint}",
        file=file,
        field=path,
        allowed="dotted paths such as " + ", ".join(valid[:3]) + ", ...",
    )


@dataclass(frozen=True)
class Parameters:
    """A complete, validated parameter set: one pantograph's groups and one catenary.

    Attributes
    ----------
    name, description : str
        From the YAML file.
    groups : dict
        Group name → frozen dataclass: ``head_suspension``, ``frame``, ``head`` (the WBL88
        pantograph) or ``lumped_pantograph``; and ``catenary`` (its kind's block). Each is
        also an attribute (``p.catenary``).
    sources : dict[str, str]
        Dotted path → source text ("Larsson & Drugge Table 1", "assumed: ...", "override").
    source_classes : dict[str, str]
        Dotted path → source class (:data:`SOURCE_CLASSES`, or "override"); empty when the
        set names no classes.
    """

    name: str
    description: str
    groups: dict[str, Any] = field(repr=False)
    sources: dict[str, str] = field(compare=False, repr=False)
    source_classes: dict[str, str] = field(default_factory=dict, compare=False, repr=False)

    def __getattr__(self, name: str) -> Any:
        groups = self.__dict__.get("groups")
        if groups is not None and name in groups:
            return groups[name]
        raise AttributeError(f"parameter set {self.__dict__.get('name')!r} has no group {name!r}")

    @property
    def pantograph_kind(self) -> str:
        """``wbl88`` (3D rigid-body pantograph) or ``lumped_mass``: whose groups the set has."""
        return next(k for k, groups in PANTOGRAPH_GROUPS.items() if set(groups) <= set(self.groups))

    @property
    def catenary_kind(self) -> str:
        """The ``catenary.model`` of the set (``lumped`` or ``fe``)."""
        cls = type(self.groups[CATENARY_GROUP])
        return next(k for k, kind in CATENARY_KINDS.items() if kind.parameters is cls)

    def field_specs(self) -> dict[str, dataclasses.Field[Any]]:
        """Dotted path → field declaration, for the groups of this set."""
        return _field_specs({g: type(v) for g, v in self.groups.items()})

    def to_dict(self) -> dict[str, Any]:
        """Flat ``{"group.field": value}`` of every parameter (floats; tuples for lists)."""
        out: dict[str, Any] = {}
        for group, values in self.groups.items():
            for key, value in dataclasses.asdict(values).items():
                out[f"{group}.{key}"] = value if isinstance(value, tuple) else float(value)
        return out

    def source(self, path: str) -> str:
        """Source of the value at dotted ``path`` (InputError for an unknown path)."""
        if path not in self.sources:
            raise _unknown_path_error(path, file=None, valid=tuple(self.field_specs()))
        return self.sources[path]

    def source_class_counts(self) -> dict[str, int]:
        """How many values of each source class: every class of :data:`SOURCE_CLASSES`,
        then "override" (values set by :meth:`with_overrides`) and "unclassed" (values of a
        set without classes beside a group borrowed with them) when there are any; empty
        when no value of the set has a class."""
        if not self.source_classes:
            return {}
        counts = dict.fromkeys(SOURCE_CLASSES, 0)
        for path in self.sources:
            name = self.source_classes.get(path, UNCLASSED)
            counts[name] = counts.get(name, 0) + 1
        return counts

    def with_overrides(self, overrides: dict[str, Any]) -> Parameters:
        """Return a copy with ``{dotted path: value}`` replaced (validated; source "override")."""
        if not overrides:
            return self
        specs = self.field_specs()
        changes: dict[str, dict[str, Any]] = {}
        for path, value in overrides.items():
            if path not in specs:
                raise _unknown_path_error(str(path), file=None, valid=tuple(specs))
            group, key = path.split(".", 1)
            changes.setdefault(group, {})[key] = _check_value(path, value, file=None, specs=specs)
        groups = dict(self.groups)
        for group, values in changes.items():
            groups[group] = dataclasses.replace(groups[group], **values)
        _check_kind_rules(groups[CATENARY_GROUP], self.catenary_kind, file=None)
        sources = dict(self.sources)
        sources.update(dict.fromkeys(overrides, OVERRIDDEN))
        classes = dict(self.source_classes)
        if classes:
            classes.update(dict.fromkeys(overrides, OVERRIDDEN))
        return dataclasses.replace(self, groups=groups, sources=sources, source_classes=classes)

    def with_catenary_kind(self, kind: str) -> Parameters:
        """The same set with its catenary block read as another kind with the same fields
        (e.g. a ``model: fe`` line as ``model: fe_modal``, its reduction, to check one
        against the other)."""
        block = CATENARY_KINDS[kind].parameters(**dataclasses.asdict(self.catenary))
        _check_kind_rules(block, kind, file=None)
        return dataclasses.replace(self, groups={**self.groups, CATENARY_GROUP: block})


def _check_kind_rules(block: Any, kind: str, *, file: str | None) -> None:
    """Cross-field rules of a catenary kind (InputError naming the first problem)."""
    for name, value, allowed in CATENARY_KINDS[kind].check(block):
        raise InputError(
            "inconsistent catenary parameters",
            file=file,
            field=f"{CATENARY_GROUP}.{name}",
            value=value,
            allowed=allowed,
        )


def list_parameter_sets() -> list[str]:
    """Names of the parameter sets shipped in ``data/parameter_sets``."""
    return sorted(p.stem for p in PARAMETER_SET_DIR.glob("*.yaml"))


def _resolve(name_or_path: str | Path) -> Path:
    candidate = Path(name_or_path)
    if candidate.suffix in (".yaml", ".yml"):
        if not candidate.is_file():
            raise InputError(
                "parameter-set file not found", file=str(candidate), allowed="an existing YAML"
            )
        return candidate
    path = PARAMETER_SET_DIR / f"{name_or_path}.yaml"
    if not path.is_file():
        names = list_parameter_sets()
        guess = nearest(str(name_or_path), names)
        hint = f"; did you mean '{guess}'?" if guess else ""
        raise InputError(
            f"unknown parameter set{hint}",
            field="parameter_set",
            value=str(name_or_path),
            allowed=", ".join(names) or "(none shipped)",
        )
    return path


def _kinds(block: dict[str, Any], file: str) -> tuple[str, str]:
    """The pantograph and catenary kinds a ``parameters`` block declares."""
    allowed = sorted({g for gs in PANTOGRAPH_GROUPS.values() for g in gs} | {CATENARY_GROUP})
    for group in block:
        if group not in allowed:
            raise InputError(
                "unknown group", file=file, field=str(group), allowed=", ".join(allowed)
            )
    present = [k for k, groups in PANTOGRAPH_GROUPS.items() if set(groups) & set(block)]
    if len(present) != 1:
        raise InputError(
            "a parameter set holds exactly one pantograph",
            file=file,
            field="parameters",
            value=sorted(set(block) - {CATENARY_GROUP}),
            allowed="; ".join(f"{k}: {', '.join(g)}" for k, g in PANTOGRAPH_GROUPS.items()),
        )
    pantograph = present[0]
    catenary = (block.get(CATENARY_GROUP) or {}).get(KIND_KEY, DEFAULT_KIND)
    if catenary not in CATENARY_KINDS:
        raise InputError(
            "unknown catenary model",
            file=file,
            field=f"{CATENARY_GROUP}.{KIND_KEY}",
            value=catenary,
            allowed=", ".join(CATENARY_KINDS),
        )
    return pantograph, catenary


def _source_class(entry: dict[str, Any], source: str, dotted: str, file: str) -> str | None:
    """The entry's source class (None when it names none), checked against its source."""
    if CLASS_KEY not in entry:
        return None
    name = entry[CLASS_KEY]
    if name not in SOURCE_CLASSES:
        raise InputError(
            "unknown source class",
            file=file,
            field=f"{dotted}.{CLASS_KEY}",
            value=name,
            allowed=", ".join(SOURCE_CLASSES),
        )
    if name == "standard" and not any(mark in source for mark in QUOTES):
        raise InputError(
            "a value of class 'standard' quotes the standard",
            file=file,
            field=f"{dotted}.source",
            value=source,
            allowed="the standard's words in quotation marks",
        )
    if (name == "assumed") != source.lower().startswith(ASSUMED_PREFIX):
        raise InputError(
            "source class and source disagree",
            file=file,
            field=f"{dotted}.{CLASS_KEY}",
            value=name,
            allowed=f"'assumed' exactly when the source starts with '{ASSUMED_PREFIX}' "
            f"(source: {source!r})",
        )
    return name


def _check_all_classed(sources: dict[str, str], classes: dict[str, str], file: str) -> None:
    """A set that names one source class names one for every value of its own (borrowed
    groups keep the classes of the set they come from)."""
    missing = [path for path in sources if path not in classes]
    if classes and missing:
        raise InputError(
            "a set that classes its sources classes every value",
            file=file,
            field=f"{missing[0]}.{CLASS_KEY}",
            allowed=", ".join(SOURCE_CLASSES),
        )


def _load_group(
    group: str, cls: type, entries: dict[str, Any], specs: dict[str, Any], file: str
) -> tuple[Any, dict[str, str], dict[str, str]]:
    """One group's dataclass, sources and source classes from its YAML mapping."""
    for key in entries:
        if f"{group}.{key}" not in specs and not (group == CATENARY_GROUP and key == KIND_KEY):
            raise _unknown_path_error(f"{group}.{key}", file=file, valid=tuple(specs))
    values: dict[str, Any] = {}
    sources: dict[str, str] = {}
    classes: dict[str, str] = {}
    for f in dataclasses.fields(cls):
        dotted = f"{group}.{f.name}"
        entry = entries.get(f.name)
        if not isinstance(entry, dict) or "value" not in entry:
            raise InputError(
                "missing parameter", file=file, field=dotted, allowed="{value: ..., source: ...}"
            )
        source = entry.get("source")
        if not isinstance(source, str) or not source.strip():
            raise InputError(
                "every value needs a source", file=file, field=dotted, allowed="non-empty text"
            )
        values[f.name] = _check_value(dotted, entry["value"], file=file, specs=specs)
        sources[dotted] = source.strip()
        name = _source_class(entry, sources[dotted], dotted, file)
        if name is not None:
            classes[dotted] = name
    return cls(**values), sources, classes


FROM_KEY = "from"  # ``group: {from: OTHER_SET}`` borrows a whole group of another set


def load_parameter_set(name_or_path: str | Path) -> Parameters:
    """Load and validate a parameter set by name (``data/parameter_sets/NAME.yaml``) or path.

    The set holds one pantograph (``head_suspension``, ``frame``, ``head`` for the WBL88
    model, or ``lumped_pantograph``) and a ``catenary`` block whose ``model`` (default
    ``lumped``) chooses the catenary kind and so the fields it must have. Every field must be
    present with a ``value`` and a non-empty ``source``, or the whole group is borrowed from
    another set, ``{from: NAME}`` (its values and sources unchanged); unknown fields,
    out-of-range values and inconsistent catenary fields raise :class:`InputError`.
    """
    return _load(name_or_path, ())


def _borrowed(block: dict[str, Any], file: str, seen: tuple[str, ...]) -> dict[str, Parameters]:
    """The sets that ``{from: NAME}`` groups of ``block`` borrow from, by group."""
    out: dict[str, Parameters] = {}
    for group, entries in block.items():
        if not (isinstance(entries, dict) and FROM_KEY in entries):
            continue
        name = entries[FROM_KEY]
        field_name = f"{group}.{FROM_KEY}"
        keys = {FROM_KEY, KIND_KEY} if group == CATENARY_GROUP else {FROM_KEY}
        if not set(entries) <= keys or not isinstance(name, str):
            raise InputError(
                "a borrowed group holds only 'from: NAME'"
                + (" and the catenary's 'model: KIND'" if group == CATENARY_GROUP else ""),
                file=file,
                field=field_name,
                allowed=", ".join(f"{k}: ..." for k in sorted(keys)),
            )
        if name in seen:
            raise InputError(
                "parameter sets borrow from each other in a cycle",
                file=file,
                field=field_name,
                value=name,
                allowed="no cycle: " + " -> ".join(seen),
            )
        other = _load(name, (*seen, name))
        if group not in other.groups:
            raise InputError(
                f"set {name!r} has no group {group!r}",
                file=file,
                field=field_name,
                value=name,
                allowed=", ".join(other.groups),
            )
        out[group] = other
    return out


def _as_kind(other: Parameters, kind: str, file: str) -> Parameters:
    """A borrowed catenary read as ``kind`` (e.g. a ``model: fe`` line as its reduction)."""
    if other.catenary_kind == kind:
        return other
    try:
        return other.with_catenary_kind(kind)
    except TypeError as exc:
        raise InputError(
            f"the catenary of {other.name!r} ({other.catenary_kind}) has other fields than "
            f"a {kind} line",
            file=file,
            field=f"{CATENARY_GROUP}.{KIND_KEY}",
            value=kind,
            allowed=f"{other.catenary_kind} or a kind with the same fields",
        ) from exc


def _load(name_or_path: str | Path, seen: tuple[str, ...]) -> Parameters:
    path = _resolve(name_or_path)
    file = str(path)
    doc = load_yaml(path).data  # YAML 1.2 numbers (1e-4), the line of a syntax error
    if not isinstance(doc, dict) or not isinstance(doc.get("parameters"), dict):
        raise InputError("missing mapping 'parameters'", file=file, field="parameters")
    block = doc["parameters"]
    borrowed = _borrowed(block, file, (*seen, path.stem))
    kinds_block = dict(block)
    if CATENARY_GROUP in borrowed:  # its own kind, or ``model:`` beside ``from:``
        own = borrowed[CATENARY_GROUP].catenary_kind
        kinds_block[CATENARY_GROUP] = {KIND_KEY: block[CATENARY_GROUP].get(KIND_KEY, own)}
    pantograph, catenary = _kinds(kinds_block, file)
    if CATENARY_GROUP in borrowed:
        borrowed[CATENARY_GROUP] = _as_kind(borrowed[CATENARY_GROUP], catenary, file)
    types = _group_types(pantograph, catenary)
    specs = _field_specs(types)
    groups: dict[str, Any] = {}
    sources: dict[str, str] = {}
    classes: dict[str, str] = {}
    own_sources: dict[str, str] = {}  # the set's own values (not borrowed): all classed or none
    own_classes: dict[str, str] = {}
    for group, cls in types.items():
        if group in borrowed:
            groups[group] = borrowed[group].groups[group]
            prefix = f"{group}."
            for mine, theirs in (
                (sources, borrowed[group].sources),
                (classes, borrowed[group].source_classes),
            ):
                mine.update({k: v for k, v in theirs.items() if k.startswith(prefix)})
            continue
        entries = block.get(group) or {}
        if not isinstance(entries, dict):
            raise InputError("group must be a mapping", file=file, field=group)
        groups[group], group_sources, group_classes = _load_group(group, cls, entries, specs, file)
        sources.update(group_sources)
        classes.update(group_classes)
        own_sources.update(group_sources)
        own_classes.update(group_classes)
    _check_all_classed(own_sources, own_classes, file)
    _check_kind_rules(groups[CATENARY_GROUP], catenary, file=file)
    return Parameters(
        name=str(doc.get("name", path.stem)),
        description=str(doc.get("description", "")),
        groups=groups,
        sources=sources,
        source_classes=classes,
    )


@dataclass(frozen=True)
class FactorRange:
    """One factor of Larsson & Drugge Table 2: symbol, dotted parameter path, low and high level."""

    symbol: str
    path: str
    low: float
    high: float
    unit: str
    source: str


def load_table2_ranges(path: str | Path = TABLE2_RANGES_FILE) -> dict[str, FactorRange]:
    """The paper's Table 2 ranges of the head-suspension factors, keyed by symbol (C, K, F, S)."""
    file = str(path)
    doc = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    source = str(doc.get("source", ""))
    ranges: dict[str, FactorRange] = {}
    for symbol, entry in doc["factors"].items():
        dotted = entry["path"]
        if dotted not in _FIELDS:
            raise _unknown_path_error(dotted, file=file)
        low = _check_value(dotted, entry["low"], file=file)
        high = _check_value(dotted, entry["high"], file=file)
        ranges[symbol] = FactorRange(symbol, dotted, low, high, str(entry["unit"]), source)
    return ranges


def table2_range(path: str) -> tuple[float, float]:
    """``(low, high)`` of Larsson & Drugge Table 2 for a dotted parameter path
    (``head_suspension.friction_N`` → (0.1, 1.0)); InputError when Table 2 has none."""
    ranges = {r.path: (r.low, r.high) for r in load_table2_ranges().values()}
    if path not in ranges:
        raise InputError(
            "Larsson & Drugge Table 2 gives no range for this parameter",
            field="path",
            value=path,
            allowed=", ".join(ranges),
        )
    return ranges[path]
