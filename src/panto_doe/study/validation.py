"""Turn schema violations of a study file into :class:`~panto_doe.errors.InputError`.

Each error names the file, the line (from :mod:`panto_doe.yamlsource`), the field as a
dotted path, the value found and what is allowed; an unknown key comes with the nearest
valid name.
"""

from __future__ import annotations

import re
import types
import typing
from typing import Any

from pydantic import BaseModel, ValidationError

from panto_doe.errors import InputError, nearest
from panto_doe.yamlsource import Path_t, YamlSource

_MISSING = object()


def field_path(path: Path_t) -> str:
    """Dotted field name of a YAML path: ``factors[2].low``."""
    text = ""
    for part in path:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text


def _strip(annotation: Any) -> list[Any]:
    """The concrete alternatives of an annotation (Optional/Union/Annotated removed)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _strip(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        out: list[Any] = []
        for arg in typing.get_args(annotation):
            out.extend(_strip(arg))
        return out
    return [annotation]


def _model_at(root: type[BaseModel], loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The pydantic model class that holds the field at ``loc`` (None when not a model)."""
    current: list[Any] = [root]
    for part in loc:
        following: list[Any] = []
        for candidate in current:
            if isinstance(candidate, type) and issubclass(candidate, BaseModel):
                info = candidate.model_fields.get(part) if isinstance(part, str) else None
                if info is not None:
                    following.extend(_strip(info.annotation))
            else:
                origin = typing.get_origin(candidate)
                args = typing.get_args(candidate)
                if origin is list and isinstance(part, int):
                    following.extend(_strip(args[0]))
                elif origin is dict and isinstance(part, str) and len(args) == 2:
                    following.extend(_strip(args[1]))
        current = following
    for candidate in current:
        if isinstance(candidate, type) and issubclass(candidate, BaseModel):
            return candidate
    return None


def _value_at(data: Any, path: Path_t) -> Any:
    """The value in ``data`` at ``path``, or the sentinel ``_MISSING``."""
    value = data
    for part in path:
        if isinstance(value, dict) and part in value:
            value = value[part]
        elif isinstance(value, list) and isinstance(part, int) and 0 <= part < len(value):
            value = value[part]
        else:
            return _MISSING
    return value


def _allowed_text(model: type[BaseModel] | None, field: str | None, ctx: dict[str, Any]) -> str:
    """What is allowed for a field, from the error context or the field's description."""
    for key, template in (
        ("expected", "{}"),
        ("gt", "> {}"),
        ("ge", "≥ {}"),
        ("lt", "< {}"),
        ("le", "≤ {}"),
        ("pattern", "text matching {}"),
        ("min_length", "at least {} items/characters"),
        ("max_length", "at most {} items/characters"),
    ):
        if key in ctx:
            return template.format(ctx[key])
    if model is not None and field is not None and field in model.model_fields:
        description = model.model_fields[field].description
        if description:
            return description
    return ""


def _short(value: Any) -> Any:
    """A value shortened for an error message."""
    text = repr(value)
    return value if len(text) <= 80 else text[:77] + "..."


def errors_from_validation(
    error: ValidationError,
    root: type[BaseModel],
    source: YamlSource,
    prefix: Path_t = (),
) -> InputError:
    """Convert a pydantic ``ValidationError`` into one :class:`InputError` (first problem
    in full, the others listed after it with their lines)."""
    problems: list[InputError] = []
    # unknown keys first: a misspelt key also shows up as a missing one, and is the cause
    items = sorted(error.errors(include_url=False), key=lambda e: e["type"] != "extra_forbidden")
    for item in items:
        loc: tuple[Any, ...] = tuple(item["loc"])
        path: Path_t = (*prefix, *loc)
        kind = item["type"]
        ctx = item.get("ctx") or {}
        last = loc[-1] if loc else None
        holder = _model_at(root, loc[:-1]) if loc else root
        field = last if isinstance(last, str) else None
        value = _value_at(source.data, path)
        if kind == "extra_forbidden":
            valid = sorted(holder.model_fields) if holder is not None else []
            guess = nearest(str(last), valid)
            hint = f"; did you mean '{guess}'?" if guess else ""
            problems.append(
                InputError(
                    f"unknown key '{last}'{hint}",
                    file=source.file,
                    line=source.line_of(path),
                    field=field_path(path),
                    allowed=", ".join(valid),
                )
            )
            continue
        if kind == "missing":
            allowed = _allowed_text(holder, field, ctx)
            problems.append(
                InputError(
                    f"required key '{last}' is missing",
                    file=source.file,
                    line=source.line_of(path[:-1]),
                    field=field_path(path),
                    allowed=allowed,
                )
            )
            continue
        message = item["msg"]
        if kind == "literal_error":
            choices = re.findall(r"'([^']*)'", str(ctx.get("expected", "")))
            guess = nearest(str(value), choices) if isinstance(value, str) else None
            message = "not an allowed value" + (f"; did you mean '{guess}'?" if guess else "")
        if kind in ("model_type", "model_attributes_type", "dict_type"):
            message = "expected a mapping of keys to values"
        problems.append(
            InputError(
                message,
                file=source.file,
                line=source.line_of(path),
                field=field_path(path),
                value=None if value is _MISSING else _short(value),
                allowed=_allowed_text(holder, field, ctx),
            )
        )
    return combine(problems)


def combine(problems: list[InputError]) -> InputError:
    """One error that carries the first problem's location and lists the others after it."""
    first = problems[0]
    if len(problems) > 1:
        others = "\n".join(f"  also: {p}" for p in problems[1:])
        first.args = (f"{first}\n{others}",)
    first.problems = problems  # type: ignore[attr-defined]
    return first
