"""Read a study file: YAML with lines → schema → design options → consistency checks.

:func:`load_study` is the single entry point; everything it raises for a bad file is an
:class:`~panto_doe.errors.InputError` naming file, line, field, value and what is allowed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from panto_doe.doe.designs.registry import DESIGN_TYPES
from panto_doe.errors import InputError, nearest
from panto_doe.resources import resolve_study
from panto_doe.schema_base import StrictModel
from panto_doe.study.checks import check_study, resolved_spans
from panto_doe.study.schema import Study
from panto_doe.study.validation import errors_from_validation, field_path
from panto_doe.yamlsource import YamlSource, load_yaml, parse_yaml


@dataclass(frozen=True)
class LoadedStudy:
    """A checked study with its source (for error lines) and its location.

    Attributes
    ----------
    study : Study
        The validated study.
    source : YamlSource
        The parsed file, with node lines.
    options : StrictModel
        The validated options of the design type.
    file : Path
        The study file (relative paths in the study are relative to its folder).
    command_line : dict
        What the command line changed (``panto-doe run --param-set … --set …``):
        ``{"param_set": reference or None, "set": {path: value}}``; empty when nothing. The
        changes are already in ``study`` (``model.parameter_set``, ``model.overrides``).
    """

    study: Study
    source: YamlSource
    options: StrictModel
    file: Path
    command_line: dict[str, Any] = field(default_factory=dict)

    @cached_property
    def parameter_set(self) -> str:
        """The parameter-set reference handed to the model: a name, or an absolute path."""
        return resolve_parameter_set(self.study.model.parameter_set, self.file.parent)

    def output_dir(self, override: str | Path | None = None) -> Path:
        """The results folder: ``override``, else the study's ``output``, else results/NAME."""
        if override is not None:
            return Path(override)
        return Path(self.study.output or f"results/{self.study.name}")

    def error(self, path: tuple[str | int, ...], message: str, **kwargs: Any) -> InputError:
        """An InputError located at ``path`` of this study file."""
        return InputError(
            message,
            file=self.source.file,
            line=self.source.line_of(path),
            field=field_path(path),
            **kwargs,
        )


def resolve_parameter_set(reference: str, base_dir: Path) -> str:
    """A parameter-set name stays a name; a YAML path becomes absolute (relative to base_dir)."""
    if reference.endswith((".yaml", ".yml")) or "/" in reference or "\\" in reference:
        path = Path(reference)
        return str(path if path.is_absolute() else (base_dir / path).resolve())
    return reference


def load_parameters(reference: str) -> Any:
    """The parameter set ``reference`` (a name or a path), through the model's loader."""
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.parameters import load_parameter_set

    return load_parameter_set(reference)


def _parameters_or_error(study: Study, source: YamlSource, reference: str) -> Any:
    try:
        return load_parameters(reference)
    except InputError as error:
        raise InputError(
            f"cannot load the parameter set: {error}",
            file=source.file,
            line=source.line_of(("model", "parameter_set")),
            field="model.parameter_set",
            value=study.model.parameter_set,
            allowed="a name in data/parameter_sets/ or a YAML path relative to the study file",
        ) from None


def _with_run_defaults(study: Study) -> Study:
    """The checked study with the spans and window the model takes when the file gives
    none (:func:`panto_doe.model.run.check_spans`), so the lock and report state them."""
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.run import check_spans

    n_spans, eval_spans = resolved_spans(study)
    window = list(check_spans(n_spans, eval_spans))
    run = study.run.model_copy(update={"n_spans": n_spans, "eval_spans": window})
    return study.model_copy(update={"run": run})


def _check_command_line(
    data: dict[str, Any], parameter_set: str | None, overrides: Mapping[str, float]
) -> None:
    """``--param-set`` and ``--set`` checked against the parameter set they apply to, each
    error naming the option (the study's own overrides are checked by :func:`check_study`)."""
    if parameter_set is not None:
        try:
            parameters = load_parameters(parameter_set)
        except InputError as error:
            raise InputError(
                f"cannot load the parameter set: {error}",
                field="--param-set",
                value=parameter_set,
                allowed="a name in data/parameter_sets/ or a YAML path (relative to the "
                "current folder)",
            ) from None
    else:
        model = data.get("model")
        reference = model.get("parameter_set") if isinstance(model, dict) else None
        if not isinstance(reference, str) or not overrides:
            return  # the study's own checks name what is wrong with model.parameter_set
        try:
            parameters = load_parameters(reference)
        except InputError:
            return
    paths = list(parameters.to_dict())
    factors = data.get("factors")
    factor_paths = {
        f.get("path") for f in (factors if isinstance(factors, list) else []) if isinstance(f, dict)
    }
    for path, value in overrides.items():
        if path not in paths:
            guess = nearest(path, paths)
            raise InputError(
                "unknown parameter path" + (f"; did you mean '{guess}'?" if guess else ""),
                field=f"--set {path}",
                value=path,
                allowed=f"a dotted path of the parameter set {parameters.name}",
            )
        if path in factor_paths:
            raise InputError(
                "this path is a factor of the study; it cannot also be fixed with --set",
                field=f"--set {path}",
                value=path,
                allowed="a path that is not a factor of the study",
            )
        try:
            parameters.with_overrides({path: value})
        except InputError as error:
            raise InputError(
                f"value not allowed for {path}",
                field=f"--set {path}",
                value=value,
                allowed=error.allowed or str(error),
            ) from None


def _with_command_line(
    source: YamlSource, parameter_set: str | None, overrides: Mapping[str, float]
) -> tuple[YamlSource, dict[str, Any]]:
    """The study source with ``--param-set`` / ``--set`` applied to its ``model`` block
    (command line wins over the file), and the record of what changed."""
    if parameter_set is None and not overrides:
        return source, {}
    data = source.data
    if not isinstance(data, dict):
        return source, {}  # refused by study_from_source with the file's own message
    if parameter_set is not None:
        parameter_set = resolve_parameter_set(parameter_set, Path.cwd())
    _check_command_line(data, parameter_set, overrides)
    model = dict(data["model"]) if isinstance(data.get("model"), dict) else {}
    if parameter_set is not None:
        model["parameter_set"] = parameter_set
    if overrides:
        file_overrides = model.get("overrides")
        merged = dict(file_overrides) if isinstance(file_overrides, dict) else {}
        merged.update({path: float(value) for path, value in overrides.items()})
        model["overrides"] = merged
    changed = YamlSource(file=source.file, data={**data, "model": model}, lines=source.lines)
    return changed, {"param_set": parameter_set, "set": dict(overrides)}


def study_from_source(
    source: YamlSource,
    file: Path,
    *,
    parameter_set: str | None = None,
    overrides: Mapping[str, float] | None = None,
) -> LoadedStudy:
    """Validate a parsed study file (schema, design options, consistency).

    ``parameter_set`` and ``overrides`` come from the command line (``--param-set``,
    ``--set``): they replace the study's ``model.parameter_set`` and are added to (and win
    over) its ``model.overrides``, checked before any run like the file's own.
    """
    source, command_line = _with_command_line(source, parameter_set, overrides or {})
    if not isinstance(source.data, dict):
        kind = "empty" if source.data is None else type(source.data).__name__
        raise InputError(
            f"a study file is a mapping of keys to values; this one is {kind}",
            file=source.file,
            line=1,
            allowed="keys " + ", ".join(Study.model_fields),
        )
    try:
        study = Study.model_validate(source.data)
    except ValidationError as error:
        raise errors_from_validation(error, Study, source) from None
    options_model = DESIGN_TYPES[study.design.type].options
    try:
        options = options_model.model_validate(study.design.options)
    except ValidationError as error:
        raise errors_from_validation(error, options_model, source, ("design", "options")) from None
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model.metrics import METRIC_NAMES

    reference = resolve_parameter_set(study.model.parameter_set, file.parent)
    check_study(
        study,
        source,
        options,
        lambda: _parameters_or_error(study, source, reference),
        METRIC_NAMES,
    )
    return LoadedStudy(
        study=_with_run_defaults(study),
        source=source,
        options=options,
        file=file,
        command_line=command_line,
    )


def load_study(
    path: str | Path,
    *,
    parameter_set: str | None = None,
    overrides: Mapping[str, float] | None = None,
) -> LoadedStudy:
    """Read, validate and check the study file at ``path``, or the shipped study of that name
    (``larsson_drugge_table3``; see :func:`panto_doe.resources.resolve_study`).

    Raises
    ------
    InputError
        For anything wrong with the file, with its line, field, value and what is allowed.

    ``parameter_set`` and ``overrides``: the command line's ``--param-set`` and ``--set``
    (see :func:`study_from_source`).
    """
    file = resolve_study(path)
    return study_from_source(
        load_yaml(file), file, parameter_set=parameter_set, overrides=overrides
    )


def parse_study(text: str, file: str | Path = "<study>") -> LoadedStudy:
    """Validate study YAML given as text (``file`` names it in errors; base of relative
    paths)."""
    return study_from_source(parse_yaml(text, str(file)), Path(file))
