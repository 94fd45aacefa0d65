"""Where the runs of one line-test analysis go: the record's CPU seconds and its runs per
stage of the search.

One record of the score table ``line_test_fe_reduced`` (``scripts/discrepancy_scores.py``:
a record of the full FE line with one effect hidden, or none, analysed on the reduced line)
is generated and analysed as the table does it (``score_case``); every run of the analysing
model is counted by the search stage it serves: ``singles``, each forward-selection pair
``pair:A+B`` (fitted), ``screen`` (the pairs' one-step screen), ``converge:A`` (a single
refitted from a paying pair), ``held_back``, ``search`` (the rest of the search), ``setup``
(the base model's runs before it). Prints the table's row and the counts.

    python benchmarks/line_record_runs.py contact_wire_mass 5400
    python benchmarks/line_record_runs.py white 5900          # a record with nothing hidden
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from panto_doe.doe.executors.sandbox import SINGLE_THREADED_BLAS  # imports no numpy

for _name, _value in SINGLE_THREADED_BLAS.items():
    os.environ.setdefault(_name, _value)  # one BLAS thread, as the score tables run
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))  # the table's script

import discrepancy_scores as scores  # noqa: E402

from panto_doe.discrepancy import line_problem, search, workflow  # noqa: E402

COUNTS: collections.Counter[str] = collections.Counter()
STAGE = ["setup"]


def _counted_simulate(simulate: Callable[..., Any]) -> Callable[..., Any]:
    def counted(*args: Any, **kwargs: Any) -> Any:
        COUNTS[STAGE[0]] += 1
        return simulate(*args, **kwargs)

    return counted


def _staged(function: Callable[..., Any], stage: Callable[[tuple], str]) -> Callable[..., Any]:
    def staged(*args: Any, **kwargs: Any) -> Any:
        before, STAGE[0] = STAGE[0], stage(args)
        try:
            return function(*args, **kwargs)
        finally:
            STAGE[0] = before

    return staged


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("label", help="the hidden effect (fe_single), or white (fe_nothing)")
    parser.add_argument("seed", type=int)
    args = parser.parse_args()
    line_problem.simulate = _counted_simulate(line_problem.simulate)
    search._fit_singles = _staged(search._fit_singles, lambda a: "singles")
    search._fit_pair = _staged(search._fit_pair, lambda a: f"pair:{a[1].name}+{a[2].name}")
    search._converge_single = _staged(search._converge_single, lambda a: f"converge:{a[1].name}")
    search._held_back = _staged(search._held_back, lambda a: "held_back")
    search._linearised_pair = _staged(search._linearised_pair, lambda a: "screen")
    workflow.search = _staged(workflow.search, lambda a: "search")
    white = args.label == "white"
    group = "fe_nothing" if white else "fe_single"
    scenario = scores.Scenario(
        "line_test", () if white else (args.label,), seed=args.seed, fe_line=True
    )
    with tempfile.TemporaryDirectory() as tmp:
        row = scores.score_case(group, args.label, scenario, Path(tmp))
    print(json.dumps(row, default=str))
    print(f"runs of the analysing model by stage (two an evaluation): {dict(COUNTS)}")


if __name__ == "__main__":
    main()
