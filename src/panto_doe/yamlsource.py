"""Load a YAML file with ``yaml.safe_load`` semantics and remember the line of every node.

Errors in a study file must name the line of the offending key or value, so the loader keeps
a map from the path of every node (a tuple of mapping keys and sequence indices) to its
1-based line number. Only PyYAML's ``SafeLoader`` constructors are used: no tags that build
Python objects, no evaluation of user text. Duplicate keys, which ``safe_load`` silently
resolves to the last one, are refused. Numbers are read as YAML 1.2 reads them: PyYAML's
YAML 1.1 resolver takes ``1e-1`` or ``1e9`` (an exponent without a decimal point) for a
string; here they are floats, as in YAML 1.2 and in every other YAML reader a user may check
a file with.

References
----------
YAML 1.1 specification (PyYAML's dialect), https://yaml.org/spec/1.1/ ; YAML 1.2.2, section
10.2.1.4 (core schema floats), https://yaml.org/spec/1.2.2/ ; PyYAML documentation,
https://pyyaml.org/wiki/PyYAMLDocumentation (``SafeLoader``, nodes and marks).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import yaml

from panto_doe.errors import InputError

Path_t = tuple[str | int, ...]

#: Largest number of nodes a document may expand to (aliases counted at every use). Guards
#: against "billion laughs" documents, which ``safe_load`` accepts but would exhaust memory
#: downstream; a real study file has a few hundred nodes.
MAX_EXPANDED_NODES = 100_000

#: PyYAML's YAML 1.1 float pattern plus YAML 1.2's exponent without a decimal point
#: (``1e9``, ``-2E-3``); integers stay integers (no dot and no exponent).
_FLOAT = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+
    |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+\.[0-9_]*
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_FLOAT_TAG = "tag:yaml.org,2002:float"


class _Loader(yaml.SafeLoader):
    """``SafeLoader`` whose plain scalars that look like numbers in YAML 1.2 are numbers."""

    yaml_implicit_resolvers: ClassVar[dict[str, list[tuple[str, re.Pattern[str]]]]] = {
        first: [(tag, regexp) for tag, regexp in resolvers if tag != _FLOAT_TAG]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }


_Loader.add_implicit_resolver(_FLOAT_TAG, _FLOAT, list("-+0123456789."))


@dataclass(frozen=True)
class YamlSource:
    """A parsed YAML document with the line of each node.

    Attributes
    ----------
    file : str
        The file name shown in error messages.
    data : Any
        The document as ``yaml.safe_load`` returns it.
    lines : dict
        Path of a node (keys and indices) → 1-based line of that node's value; the path of a
        mapping key's own line is stored under ``path + ("<key>",)``.
    """

    file: str
    data: Any
    lines: dict[Path_t, int] = field(default_factory=dict)

    def line_of(self, path: Path_t) -> int | None:
        """Return the line of ``path``, or of its nearest ancestor that has one."""
        probe = tuple(path)
        key_line = self.lines.get((*probe, "<key>"))
        if key_line is not None:
            return key_line
        while probe:
            if probe in self.lines:
                return self.lines[probe]
            probe = probe[:-1]
            key_line = self.lines.get((*probe, "<key>"))
            if key_line is not None:
                return key_line
        return self.lines.get(())


def _expanded_size(node: yaml.Node, memo: dict[int, int]) -> int:
    """Number of nodes ``node`` expands to, counting aliased nodes at every use."""
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = 1  # a recursive alias counts once; PyYAML constructs it as a cycle
    if isinstance(node, yaml.MappingNode):
        total = 1 + sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    elif isinstance(node, yaml.SequenceNode):
        total = 1 + sum(_expanded_size(v, memo) for v in node.value)
    else:
        total = 1
    memo[key] = total
    return total


def _key_of(loader: yaml.SafeLoader, key_node: yaml.Node) -> Any:
    """The constructed value of a mapping key (a scalar), or its text for composite keys."""
    if isinstance(key_node, yaml.ScalarNode):
        return loader.construct_object(key_node, deep=True)
    return f"<{key_node.id} key>"


def _record(
    loader: yaml.SafeLoader,
    node: yaml.Node,
    path: Path_t,
    lines: dict[Path_t, int],
    file: str,
    seen: set[int],
) -> None:
    """Walk ``node`` and record the line of every path; refuse duplicate keys."""
    lines.setdefault(path, node.start_mark.line + 1)
    if id(node) in seen:  # an alias: its children were recorded under the anchor's path
        return
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        keys: dict[Any, int] = {}
        for key_node, value_node in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                _record(loader, value_node, path, lines, file, seen)
                continue
            key = _key_of(loader, key_node)
            line = key_node.start_mark.line + 1
            try:
                hash(key)
            except TypeError:
                raise InputError(
                    "a mapping key must be a plain name", file=file, line=line, allowed="a name"
                ) from None
            if key in keys:
                raise InputError(
                    f"key {key!r} appears twice in the same mapping (first on line {keys[key]})",
                    file=file,
                    line=line,
                    field=".".join(str(p) for p in (*path, key)),
                    allowed="each key once",
                )
            keys[key] = line
            lines[(*path, key, "<key>")] = line
            _record(loader, value_node, (*path, key), lines, file, seen)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            _record(loader, item, (*path, index), lines, file, seen)


def parse_yaml(text: str, file: str) -> YamlSource:
    """Parse YAML ``text`` as ``yaml.safe_load`` would, keeping node lines.

    Parameters
    ----------
    text : str
        The YAML document.
    file : str
        Name used in error messages.

    Returns
    -------
    YamlSource

    Raises
    ------
    InputError
        Syntax errors (with their line), several documents in one file, duplicate keys,
        documents that expand beyond :data:`MAX_EXPANDED_NODES` nodes, nesting too deep.
    """
    try:
        loader = _Loader(text)
    except yaml.reader.ReaderError as error:
        raise InputError(
            f"character {error.character!r} (code {error.character:#x}) is not allowed in YAML"
            if isinstance(error.character, int)
            else str(error),
            file=file,
            line=text.count("\n", 0, error.position) + 1,
            allowed="printable text",
        ) from None
    try:
        node = loader.get_single_node()
        if node is None:
            return YamlSource(file=file, data=None, lines={(): 1})
        if _expanded_size(node, {}) > MAX_EXPANDED_NODES:
            raise InputError(
                f"the document expands to more than {MAX_EXPANDED_NODES} nodes "
                "(aliases of aliases?)",
                file=file,
                line=node.start_mark.line + 1,
                allowed="a study file of ordinary size",
            )
        lines: dict[Path_t, int] = {}
        _record(loader, node, (), lines, file, set())
        data = loader.construct_document(node)
    except InputError:
        raise
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        problem = error.problem or error.context or "invalid YAML"
        raise InputError(
            f"YAML syntax error: {problem}",
            file=file,
            line=mark.line + 1 if mark is not None else None,
            allowed="YAML (https://yaml.org/spec/1.1/)",
        ) from None
    except yaml.YAMLError as error:
        raise InputError(f"YAML error: {error}", file=file, allowed="YAML") from None
    except (ValueError, TypeError, OverflowError) as error:  # e.g. a date like 2024-02-30
        raise InputError(
            f"YAML value error: {error}", file=file, allowed="valid YAML values"
        ) from None
    except RecursionError:
        raise InputError(
            "the YAML nesting is too deep", file=file, allowed="a study file of ordinary depth"
        ) from None
    finally:
        loader.dispose()
    return YamlSource(file=file, data=data, lines=lines)


def load_yaml(path: str | Path) -> YamlSource:
    """Read and parse the YAML file at ``path`` (see :func:`parse_yaml`)."""
    source = Path(path)
    try:
        raw = source.read_bytes()
    except FileNotFoundError:
        raise InputError("file not found", file=str(source), allowed="an existing file") from None
    except IsADirectoryError:
        raise InputError("is a folder, not a file", file=str(source), allowed="a file") from None
    except OSError as error:
        raise InputError(f"cannot read: {error.strerror}", file=str(source)) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError(
            f"not UTF-8 text (byte {error.start})", file=str(source), allowed="UTF-8 text"
        ) from None
    return parse_yaml(text, str(source))
