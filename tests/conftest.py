"""The order the suite's files are handed to the xdist workers: the longest first.

Under ``-n auto --dist loadfile`` (the README's command) each file is one unit of work and
the workers take the units in collection order (``--no-loadscope-reorder`` in pyproject's
pytest section: xdist's own reorder, by the number of tests in a file, hands a long file of
one test out last, and the run then waits for it alone). The files measured longest
(``--durations``) come first, longest first, then every other file holding a slow test, then
the rest, each in its collection order: the short files fill the workers' ends. A file not
named here only runs later; nothing is left out.
"""

from __future__ import annotations

from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
#: The files measured longest, longest first (paths under tests/).
LONGEST_FIRST = (
    "discrepancy/test_silverbox.py",
    "discrepancy/test_sensor_inertia.py",
    "model/test_fe_modal.py",
    "test_table3_fe.py",
    "discrepancy/test_fe_line_records.py",
)


def _rank(item: pytest.Item, slow_files: set[Path]) -> int:
    path = Path(item.path).resolve()
    name = path.relative_to(HERE).as_posix() if path.is_relative_to(HERE) else ""
    if name in LONGEST_FIRST:
        return LONGEST_FIRST.index(name)
    return len(LONGEST_FIRST) + (0 if path in slow_files else 1)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Sort the items by their file's rank (a stable sort: each file keeps its own order)."""
    slow_files = {Path(i.path).resolve() for i in items if i.get_closest_marker("slow")}
    items.sort(key=lambda item: _rank(item, slow_files))
