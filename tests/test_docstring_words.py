"""Docstrings say what code does, not when it was measured or which issue asked for it:
no timings (they go stale; results belong in docs/ with their command) and no issue
numbers, in every package."""

from __future__ import annotations

import ast
import re
from pathlib import Path

SOURCE = Path(__file__).parents[1] / "src" / "panto_doe"
#: A timing (``0.4 s CPU``, ``25 ms of CPU``, ``1.3x faster``, ``5-10 % faster``) or an
#: issue reference (``issue 29``, ``issue #29``).
STALE = re.compile(
    r"\b\d+(\.\d+)?\s?(ms|µs|s) (of )?CPU\b"
    r"|\b\d+(\.\d+)?\s?[x×] (faster|slower)\b"
    r"|\b\d+(\.\d+)?\s?% (faster|slower)\b"
    r"|\bissue #?\d+\b",
    re.IGNORECASE,
)


def _docstrings(tree: ast.Module) -> list[tuple[int, str]]:
    nodes = [tree, *(n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef | ast.ClassDef))]
    nodes += [n for n in ast.walk(tree) if isinstance(n, ast.AsyncFunctionDef)]
    return [(getattr(n, "lineno", 1), d) for n in nodes if (d := ast.get_docstring(n))]


def _stale_lines() -> list[str]:
    found = []
    for path in sorted(SOURCE.rglob("*.py")):
        relative = path.relative_to(SOURCE)
        for line, text in _docstrings(ast.parse(path.read_text(encoding="utf-8"))):
            found += [f"{relative}:{line}: {m.group(0)}" for m in STALE.finditer(text)]
    return found


def test_no_docstring_carries_a_timing_or_an_issue_number() -> None:
    assert _stale_lines() == []


def test_the_pattern_finds_timings_and_issue_numbers() -> None:
    assert STALE.search("pandas costs 0.4 s CPU to import")
    assert STALE.search("two 1.3x faster") and STALE.search("5 % faster, measured")
    assert STALE.search("as issue #29 asked") and STALE.search("see Issue 7")
    assert not STALE.search("a 0.5 s window") and not STALE.search("3 × 4 runs")
