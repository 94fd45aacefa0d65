"""CPU seconds of one line-test evaluation on the reduced FE line: the contact as Exudyn's
connector against the former Python load.

An evaluation is a run of the reduced line per speed of a line record
(synthetic.FE_LINE_REDUCED: four spans, 200 and 250 km/h, unfiltered, sampled every 2 ms),
as ``benchmarks/fe_modal_line_fit.py`` makes it. Measured side by side, interleaved:

- before: the contact a ``LoadCoordinate`` whose Python user function reads the contact
  marker and evaluates the penalty law at every call (once per Newton iteration and contact
  point), emulated by replacing ``fe_modal._add_contact`` with that former form;
- after: the contact a coordinate spring-damper with a symbolic law whose stiffness and
  offset are set once a step (``fe_modal._add_contact``).

Each repeat moves the head friction to a value no run has had; medians over the repeats,
their ratio, and the largest difference of the contact forces between the two. One BLAS
thread, as the score tables run.

    python benchmarks/fe_modal_contact.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from unittest import mock

from panto_doe.doe.executors.sandbox import SINGLE_THREADED_BLAS  # imports no numpy

for _name, _value in SINGLE_THREADED_BLAS.items():
    os.environ.setdefault(_name, _value)  # one BLAS thread, as the DOE workers
sys.path.insert(0, str(Path(__file__).resolve().parent))  # the evaluation of a fit

import numpy as np  # noqa: E402
from fe_modal_line_fit import evaluation  # noqa: E402

from panto_doe.model.catenary import fe, fe_modal  # noqa: E402

FRICTION_PATH = "head_suspension.friction_N"


def _former_add_contact(b: Any, cp: fe.FECatenary, state: Any) -> None:
    """The former contact: a Python load evaluated at every call (its sensor holds −F)."""
    fe_modal.follow_contact(b, cp, state)
    load = b.mbs.AddLoad(
        b.ii.LoadCoordinate(
            markerNumber=state.point.marker, loadUserFunction=lambda mb, t, ld: -state.evaluate()
        )
    )
    b.sensors[f"{state.point.name}_contact_force"] = b.mbs.AddSensor(
        b.ii.SensorLoad(loadNumber=load, storeInternal=True, writeToFile=False)
    )


@contextlib.contextmanager
def contact(how: str) -> Iterator[float]:
    """The contact as ``how`` ("before" or "after") says; yields the sign of its sensor."""
    if how == "after":
        yield 1.0
        return
    with mock.patch.object(fe_modal, "_add_contact", _former_add_contact):
        yield -1.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    for how in ("before", "after"):  # compile, solve the base line's modes
        with contact(how):
            evaluation({})
    cpu: dict[str, list[float]] = {"before": [], "after": []}
    largest = 0.0
    for r in range(args.repeats):
        value = {FRICTION_PATH: 0.3 + 0.01 * (r + 1)}
        out = {}
        for how in ("before", "after") if r % 2 == 0 else ("after", "before"):
            with contact(how) as sign:
                seconds, forces = evaluation(value)
            cpu[how].append(seconds)
            out[how] = sign * forces
        largest = max(largest, float(np.max(np.abs(out["after"] - out["before"]))))
    b, a = (float(np.median(cpu[how])) for how in ("before", "after"))
    print(f"one evaluation (a run at 200 and at 250 km/h), medians of {args.repeats}")
    print("| contact | CPU-s |\n|---|---|")
    print(f"| Python load (before) | {b:.2f} |\n| connector (after) | {a:.2f} |")
    print(f"before / after {b / a:.2f}; largest contact-force difference {largest:.1e} N")


if __name__ == "__main__":
    main()
