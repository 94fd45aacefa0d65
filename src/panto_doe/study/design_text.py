"""What ``panto-doe design`` prints: the design's first rows, its run count and, for a
two-level fraction, the resolution, the defining relation and the alias structure to
3-factor words (Minitab's default printout)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from panto_doe.doe.designs.registry import DESIGN_TYPES
from panto_doe.doe.designs.words import (
    alias_chains,
    defining_relation,
    resolution,
    signed_name,
)
from panto_doe.errors import InputError
from panto_doe.study.binding import DesignTable
from panto_doe.study.loading import LoadedStudy

ROMAN = {2: "II", 3: "III", 4: "IV", 5: "V", 6: "VI", 7: "VII", 8: "VIII"}


def _head(natural: pd.DataFrame, rows: int) -> str:
    shown = natural.head(rows).to_string(index=False)
    left = len(natural) - min(rows, len(natural))
    return shown + (f"\n… {left} more run(s) in design.csv" if left else "")


def alias_lines(coded: pd.DataFrame, names: list[str], max_order: int | None = 3) -> list[str]:
    """Resolution, defining relation and alias chains (to ``max_order``-factor words) of the
    distinct ±1 runs of ``coded``; empty for a full factorial or non-±1 runs."""
    matrix = coded[names].to_numpy(dtype=float)
    keep = np.all(np.isin(matrix, (-1.0, 1.0)), axis=1)
    matrix = np.unique(matrix[keep], axis=0)
    if len(matrix) == 0:
        return []
    try:
        words = defining_relation(matrix)
    except InputError as error:  # a saturated screening design: too many words to list
        return [f"alias structure not listed: {error.message}"]
    if not words and len(matrix) == 2 ** len(names):
        return ["no aliasing: a full factorial, every effect estimable on its own"]
    if not words:
        return [
            "no defining relation: a non-regular design (e.g. a 12-run Plackett–Burman), "
            "two-factor interactions partially aliased with main effects"
        ]
    res = resolution(words)
    relation = " = ".join(signed_name(s, w, names) for s, w in words)
    chains = alias_chains(words, names, max_order)
    order = "all words" if max_order is None else f"up to {max_order}-factor words"
    lines = [
        f"resolution {ROMAN.get(res, str(res)) if res else '—'}",
        f"defining relation: I = {relation}",
        f"alias structure ({order}):",
    ]
    lines.extend(f"  {chain}" for chain in chains["chain"])
    return lines


def design_text(loaded: LoadedStudy, table: DesignTable, rows: int = 8) -> str:
    """The terminal printout of ``panto-doe design``."""
    study = loaded.study
    names = [f.name for f in study.factors]
    lines = [
        f"study {study.name}: design {study.design.type}, {len(table.natural)} run(s), "
        f"{len(names)} factor(s)",
        _head(table.natural, rows),
    ]
    generators = table.info.get("generators")
    if generators:
        lines.append("generators: " + ", ".join(str(g) for g in generators))
    if DESIGN_TYPES[study.design.type].two_level and table.coded is not None and names:
        lines.extend(alias_lines(table.coded, names))
    return "\n".join(lines)
