"""Why the defaults missed at four Table 2 corners: step, tolerance, chaos.

Runs the four corner × speed cells that missed the 1 % goal at h = 5e-4 s (C−K+F−S+ and
C−K−F−S+ at 220 km/h, C−K+F−S− and C−K−F−S− at 300 km/h; WBL88 on the lumped line, 12 spans,
the two middle spans evaluated) and compares every run with the finest one of its cell.

``--mode steps`` (default): h = 5e-4 … 3.125e-5 s at the default Newton tolerance, and 5e-4
and 1.25e-4 s at a Newton tolerance of 1e-6. ``--mode perturb``: at fixed small steps
(1.25e-4, 6.25e-5 s) the preload changed by a relative 1e-6, −1e-6 and 1e-4; the reference
of a cell is then its unperturbed run at the same step. ``--mode settings``: the two cells
that converge smoothly at 5e-4 and 1.25e-4 s with the generalized-α spectral radius 0.98 and
1.0 (default 0.9: numerical damping) and without stagger; the reference of a run is the
1.25e-4 s run of the same variant. Separating (a) step error, (b) Newton tolerance and
(c) sensitivity of the trajectory itself: (a) converges smoothly in h, (b) moves with the
tolerance, (c) moves as much under a tiny perturbation at a fixed step.

Per run and strip: σ [N] and its deviation from the reference [%], the same of the 0–20 Hz
filtered force (EN 50318's band), the RMS force difference before the reference's first
contact loss [N] (the step error of the smooth motion), the first time the forces part by
more than 5 N, and the contact losses (force 0 after > 0) in the window.
``--growth`` adds, per perturbed run, the largest force difference in each 0.5 s of the record
(exponential growth that saturates: chaos; growth that decays again: a transient sensitivity).

Usage: ``python benchmarks/contact_loss_probe.py [--mode steps|perturb|settings] [--growth]``
(steps ≈ 160 CPU-s, perturb ≈ 170 CPU-s, settings ≈ 60 CPU-s).
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np
from convergence_defaults import table2_corners

from panto_doe.model import RunConditions, build_model, load_parameter_set
from panto_doe.model.filters import lowpass
from panto_doe.model.simulate import end_time_s, run_model, solver_settings

CELLS = (("C-K+F-S+", 220.0), ("C-K+F-S-", 300.0), ("C-K-F-S+", 220.0), ("C-K-F-S-", 300.0))
STEPS_S = (5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5)
PERTURB_STEPS_S = (1.25e-4, 6.25e-5)
PERTURBATIONS = (1e-6, -1e-6, 1e-4)  # relative change of head_suspension.preload_N
STRIPS = ("front", "rear")
PARTING_N = 5.0  # a force difference well above the ~1 N step error of a converged pair
EN50318_BAND_HZ = 20.0

SMOOTH_CELLS = (("C-K-F-S+", 220.0), ("C-K-F-S-", 300.0))
#: variants of --mode settings: (spectral radius, stagger on)
SETTINGS = ((0.9, True), (0.98, True), (1.0, True), (0.9, False))

#: corner, speed, step, Newton tolerance, preload perturbation, spectral radius, stagger on
Task = tuple[str, float, float, float, float, float, bool]


def _tasks(mode: str) -> list[Task]:
    """Every run of ``mode`` (:data:`Task`)."""
    default = RunConditions(speed_kmh=1.0)
    tol, radius = default.newton_relative_tolerance, default.spectral_radius
    if mode == "steps":
        runs = [(h, tol) for h in STEPS_S] + [(5e-4, 1e-6), (1.25e-4, 1e-6)]
        return [(c, v, h, t, 0.0, radius, True) for c, v in CELLS for h, t in runs]
    if mode == "settings":
        return [
            (c, v, h, tol, 0.0, rho, stagger)
            for c, v in SMOOTH_CELLS
            for rho, stagger in SETTINGS
            for h in (5e-4, 1.25e-4)
        ]
    return [
        (c, v, h, tol, d, radius, True)
        for c, v in CELLS
        for h in PERTURB_STEPS_S
        for d in (0.0, *PERTURBATIONS)
    ]


def _run(task: Task) -> dict[str, Any]:
    """Contact-force series (1 kHz) and window of one run."""
    corner, speed, step, tol, perturbation, radius, stagger = task
    overrides = dict(table2_corners())[corner]
    params = load_parameter_set("larsson_drugge_table1").with_overrides(overrides)
    preload = params.head_suspension.preload_N * (1.0 + perturbation)
    params = params.with_overrides({"head_suspension.preload_N": preload})
    if not stagger:
        params = params.with_overrides({"catenary.zigzag_amplitude_m": 0.0})
    run = RunConditions(
        speed_kmh=speed,
        time_step_s=step,
        newton_relative_tolerance=tol,
        spectral_radius=radius,
        time_limit_s=3600.0,
    )
    model = build_model(params, run)
    try:
        ts = run_model(model, solver_settings(run, end_time_s(model), model))
    finally:
        model.reset()
    span = params.catenary.span_length_m
    x = ts["position_m"]
    window = (x >= run.eval_spans[0] * span) & (x < run.eval_spans[1] * span)
    forces = {s: ts[f"contact_force_{s}_N"] for s in STRIPS}
    return {"task": task, "t": ts["time_s"], "window": window, "forces": forces}


def _sigma(run: dict[str, Any], strip: str, band_hz: float = 0.0) -> float:
    force = run["forces"][strip]
    if band_hz > 0:
        force = lowpass(run["t"], force, band_hz)
    return float(np.std(force[run["window"]]))


def _losses(run: dict[str, Any], strip: str) -> int:
    in_contact = run["forces"][strip][run["window"]] > 0.0
    return int(np.sum(in_contact[:-1] & ~in_contact[1:]))


def _compare(run: dict[str, Any], ref: dict[str, Any], strip: str) -> str:
    """One strip's row cells: σ, deviations (raw and 0–20 Hz), RMS difference before the
    first contact loss of the reference, parting time."""
    diff = run["forces"][strip] - ref["forces"][strip]
    parted = np.nonzero(np.abs(diff) > PARTING_N)[0]
    part = f"{ref['t'][parted[0]]:6.2f}" if parted.size else "     -"
    s, s_ref = _sigma(run, strip), _sigma(ref, strip)
    band = 100 * (_sigma(run, strip, EN50318_BAND_HZ) / _sigma(ref, strip, EN50318_BAND_HZ) - 1)
    lost = np.nonzero(np.min([ref["forces"][s] for s in STRIPS], axis=0) <= 0.0)[0]
    before = slice(0, lost[0] if lost.size else diff.size)  # before the reference's first loss
    rms = float(np.sqrt(np.mean(diff[before] ** 2)))
    return f"{s:7.3f} {100 * (s / s_ref - 1):+7.2f} {band:+7.2f} {rms:6.2f} {part}"


def _growth(run: dict[str, Any], ref: dict[str, Any], strip: str) -> str:
    t, diff = ref["t"], np.abs(run["forces"][strip] - ref["forces"][strip])
    edges = np.arange(0.0, t[-1], 0.5)
    return " ".join(f"{diff[(t >= a) & (t < a + 0.5)].max():.0e}" for a in edges)


def _reference(runs: list[dict[str, Any]], run: dict[str, Any], mode: str) -> dict[str, Any]:
    """The finest default-tolerance run of the cell (steps), its unperturbed run at the same
    step (perturb) or the 1.25e-4 s run of the same variant (settings)."""
    corner, speed, step, _, _, radius, stagger = run["task"]
    same = [r for r in runs if r["task"][:2] == (corner, speed)]
    if mode == "steps":
        return min(same, key=lambda r: (r["task"][2], -r["task"][3]))
    if mode == "settings":
        return next(
            r for r in same if r["task"][2] == 1.25e-4 and r["task"][5:] == (radius, stagger)
        )
    return next(r for r in same if r["task"][2] == step and r["task"][4] == 0.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=("steps", "perturb", "settings"), default="steps")
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--growth", action="store_true", help="force difference per 0.5 s")
    args = parser.parse_args()
    with ProcessPoolExecutor(args.workers) as pool:
        runs = list(pool.map(_run, _tasks(args.mode)))
    print(
        f"mode {args.mode}; per strip: sigma [N], dsig %, dsig 0-20 Hz %, "
        "RMS dF before the first loss [N], parting > 5 N [s]"
    )
    print(
        f"{'cell':<13} {'h s':>9} {'tol':>6} {'dP/P':>6} {'rho':>4} {'zz':>2} {'losses f/r':>10}"
        "  front | rear"
    )
    for run in runs:
        corner, speed, step, tol, perturbation, radius, stagger = run["task"]
        ref = _reference(runs, run, args.mode)
        cells = " | ".join(_compare(run, ref, s) for s in STRIPS)
        losses = f"{_losses(run, 'front')}/{_losses(run, 'rear')}"
        label = (
            f"{corner} {speed:3.0f} {step:9.3g} {tol:6.0e} {perturbation:+6.0e} {radius:4.2f}"
            f" {'on' if stagger else 'no'}"
        )
        print(f"{label} {losses:>10}  {cells}")
        if args.growth and run is not ref:
            for strip in STRIPS:
                print(f"    max |dF| per 0.5 s, {strip}: {_growth(run, ref, strip)}")
    _print_spread(runs)


def _print_spread(runs: list[dict[str, Any]]) -> None:
    """Mean and sample spread of σ over the runs of each cell (steps and perturbations alike:
    where the runs are decorrelated, the spread of the statistic itself)."""
    print("sigma over the runs of a cell: mean [N], sd [%] (front | rear)")
    for corner, speed in CELLS:
        same = [r for r in runs if r["task"][:2] == (corner, speed)]
        if len(same) < 2:
            continue
        cells = []
        for strip in STRIPS:
            sigmas = [_sigma(r, strip) for r in same]
            mean = float(np.mean(sigmas))
            cells.append(f"{mean:7.2f} {100 * np.std(sigmas, ddof=1) / mean:5.1f}")
        print(f"{corner} {speed:3.0f} ({len(same)} runs) {' | '.join(cells)}")


if __name__ == "__main__":
    main()
