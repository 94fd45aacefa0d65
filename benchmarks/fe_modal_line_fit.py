"""CPU seconds of one line-test evaluation on the reduced FE line, as a fit makes them.

An evaluation of a line test's fit (``line_problem``) is one run of the reduced line per
speed of the record (synthetic.FE_LINE_REDUCED: four spans, 200 and 250 km/h, unfiltered,
sampled every 2 ms) after one parameter has moved. Measured side by side for one effect of
each kind — the pantograph's (head friction), the catenary's damping (mass-proportional),
its mass and its tension (contact wire) — with the modes solved

- before: once per catenary block and cut-off (the caches keyed on the whole block, the
  Ritz step with the dropper shapes always taken), emulated by replacing ``fe.design_key``
  and ``fe_modal.kept_modes`` with the former rules;
- after: once per static design (``fe.design_key``) and number of kept modes, every mode
  without the Ritz step when the kept modes and the dropper shapes span the line.

Each evaluation starts as in a fit, the base line's modes solved and cached, nothing else;
each repeat moves the parameter to a value no run has had; medians over the repeats, their
ratio, and the largest difference of the contact forces between the two (the same value).
Beside it, the pieces of a new static design: the eigen-solution, the Ritz step, the step
coefficients. One BLAS thread (``sandbox.SINGLE_THREADED_BLAS``), as the score tables run.

    python benchmarks/fe_modal_line_fit.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import math
import os
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from unittest import mock

from panto_doe.doe.executors.sandbox import SINGLE_THREADED_BLAS  # imports no numpy

for _name, _value in SINGLE_THREADED_BLAS.items():
    os.environ.setdefault(_name, _value)  # one BLAS thread, as the DOE workers
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))  # the generators

import numpy as np  # noqa: E402
from generators.synthetic import FE_LINE_REDUCED, LINE_SPEEDS_KMH  # noqa: E402

from panto_doe.discrepancy.line_problem import STRIPS  # noqa: E402
from panto_doe.model import RunConditions, load_parameter_set, simulate  # noqa: E402
from panto_doe.model.catenary import fe, fe_modal  # noqa: E402

OUTPUT_PERIOD_S = 0.002  # the synthetic records' sampling
#: (effect, parameter path) moved by an evaluation
EFFECTS = (
    ("head_friction", "head_suspension.friction_N"),
    ("catenary_mass_damping", "catenary.rayleigh_mass_coefficient_per_s"),
    ("contact_wire_mass", "catenary.contact_wire_mass_kg_per_m"),
    ("contact_wire_tension", "catenary.contact_wire_tension_N"),
)


def _former_kept_modes(w2: np.ndarray, top_hz: float, n_droppers: int) -> int:
    """The former rule: the modes up to ``top_hz``, the Ritz step whatever their number."""
    return int(np.count_nonzero(w2 <= (2.0 * math.pi * top_hz) ** 2))


@contextlib.contextmanager
def solved(how: str) -> Iterator[None]:
    """The modes solved as ``how`` ("before" or "after") says (module doc)."""
    if how == "after":
        yield
        return
    with (
        mock.patch.object(fe, "design_key", lambda cp: cp),
        mock.patch.object(fe_modal, "kept_modes", _former_kept_modes),
    ):
        yield


def _conditions(speed_kmh: float) -> RunConditions:
    return RunConditions(
        speed_kmh=speed_kmh,
        n_spans=FE_LINE_REDUCED.analysed_spans,
        eval_spans=(1, 3),
        output_period_s=OUTPUT_PERIOD_S,
        lowpass_hz=0.0,
    )


def evaluation(values: dict[str, float]) -> tuple[float, np.ndarray]:
    """CPU seconds of one evaluation (a run per speed) and its contact forces, from the
    state of a fit: the caches holding the base line's modes alone."""
    base = load_parameter_set(FE_LINE_REDUCED.analysed_with)
    fe_modal._taut_line.cache_clear()
    fe_modal._reduced_line.cache_clear()
    band = fe_modal.band_hz(0.0, OUTPUT_PERIOD_S)
    for speed in LINE_SPEEDS_KMH:
        top = fe_modal.cutoff_hz(base.catenary, speed / 3.6, band)
        fe_modal.modal_line(base.catenary, FE_LINE_REDUCED.analysed_spans, top)
    params = base.with_overrides(values)
    forces = []
    c0 = time.process_time()
    for speed in LINE_SPEEDS_KMH:
        columns = simulate(params, _conditions(speed)).columns
        forces += [columns[f"contact_force_{s}_N"] for s in STRIPS]
    return time.process_time() - c0, np.concatenate(forces)


def pieces() -> None:
    """CPU seconds of what a new static design solves, once each."""
    cp = load_parameter_set(FE_LINE_REDUCED.analysed_with).catenary
    key = fe.design_key(dataclasses.replace(cp, contact_wire_mass_kg_per_m=1.0))
    c0 = time.process_time()
    design, K, M, position, w2, every_mode = fe_modal._taut_line(key, FE_LINE_REDUCED.n_spans)
    c1 = time.process_time()
    top = fe_modal.cutoff_hz(cp, LINE_SPEEDS_KMH[-1] / 3.6, fe_modal.band_hz(0.0, OUTPUT_PERIOD_S))
    n_kept = _former_kept_modes(w2, top, 0)
    nodes = 4 * design.dropper_nodes
    omega, _ = fe_modal._with_dropper_shapes(
        K, M, every_mode[:, :n_kept], position[nodes + fe.CW_W], position[nodes + fe.MW_W]
    )
    c2 = time.process_time()
    damping = cp.rayleigh_mass_coefficient_per_s + cp.rayleigh_stiffness_coefficient_s * omega**2
    fe_modal.step_coefficients(omega, damping, 5e-4)
    c3 = time.process_time()
    print(
        f"a new static design ({len(w2)} free coordinates, {n_kept} modes below {top:.0f} Hz, "
        f"{len(nodes)} droppers): design and eigen-solution {c1 - c0:.2f}, Ritz step "
        f"{c2 - c1:.2f}, step coefficients {c3 - c2:.3f} CPU-s"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    base = load_parameter_set(FE_LINE_REDUCED.analysed_with).to_dict()
    for how in ("before", "after"):  # compile the kernel, solve the base line's modes
        with solved(how):
            evaluation({})
    pieces()
    cpu: dict[tuple[str, str], list[float]] = {}
    largest: dict[str, float] = {}
    for r in range(args.repeats):
        for name, path in EFFECTS:
            value = {path: float(base[path]) * (1.0 + 0.02 * (r + 1))}
            out = {}
            for how in ("before", "after") if r % 2 == 0 else ("after", "before"):
                with solved(how):
                    seconds, out[how] = evaluation(value)
                cpu.setdefault((name, how), []).append(seconds)
            difference = float(np.max(np.abs(out["after"] - out["before"])))
            largest[name] = max(largest.get(name, 0.0), difference)
    print(f"one evaluation = a run at each of {LINE_SPEEDS_KMH} km/h; medians of {args.repeats}")
    print("| effect moved | before CPU-s | after CPU-s | before / after | max |ΔF| [N] |")
    print("|---|---|---|---|---|")
    for name, _ in EFFECTS:
        b, a = (float(np.median(cpu[name, how])) for how in ("before", "after"))
        print(f"| {name} | {b:.2f} | {a:.2f} | {b / a:.2f} | {largest[name]:.1e} |")


if __name__ == "__main__":
    main()
