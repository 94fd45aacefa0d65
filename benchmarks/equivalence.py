"""Same numbers before and after a refactor: the quick study, single runs, discrepancy runs.

Runs the shipped study ``quick_check`` (design, runs, analysis, report) and ``panto-doe
simulate`` (the default WBL88 set on the lumped line), one run of the EN 50318 reference
set (the lumped-mass pantograph on the finite-element line) through the API, and ``panto-doe
discrepancy`` on one cheap experiment of each kind (:func:`_discrepancy_runs`); gathers every
number of their results (``runs.csv``, every JSON and CSV file of the analysis,
``metrics.json``, ``discrepancy.json``) and writes them as one JSON file, or compares them
with such a file.

Usage (the checkout whose ``panto_doe`` is imported is the one measured)::

    python benchmarks/equivalence.py --write before.json     # on the reference checkout
    python benchmarks/equivalence.py --against before.json   # on the changed checkout

Exit 0 when every number agrees to ``RELATIVE_TOLERANCE`` and the two hold the same names,
1 otherwise (the differing names are printed).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

#: The same code on the same inputs gives the same floating-point operations; 1e-12 leaves
#: room for nothing but a changed order of summation in a library call.
RELATIVE_TOLERANCE = 1e-12
#: Columns and keys that change from run to run by design (clock, host, versions, paths).
VOLATILE = ("wall_time_s", "host", "versions", "elapsed", "created", "time_utc", "path")


def _cli(*args: str) -> None:
    command = [sys.executable, "-m", "panto_doe.cli", "--quiet", *args]
    subprocess.run(command, check=True)


def _numbers(value: Any, prefix: str, out: dict[str, float]) -> None:
    """Every finite-or-not float under ``value`` by its key path."""
    if isinstance(value, dict):
        for key, item in value.items():
            _numbers(item, f"{prefix}.{key}", out)
    elif isinstance(value, list):
        for index, item in enumerate(value):
            _numbers(item, f"{prefix}[{index}]", out)
    elif isinstance(value, bool) or value is None:
        return
    elif isinstance(value, int | float):
        out[prefix] = float(value)
    elif isinstance(value, str):
        try:
            out[prefix] = float(value)
        except ValueError:
            return


def _csv_numbers(path: Path, prefix: str, out: dict[str, float]) -> None:
    with path.open(encoding="utf-8", newline="") as handle:
        for index, row in enumerate(csv.DictReader(handle)):
            for key, text in row.items():
                if key and not any(word in key for word in VOLATILE):
                    _numbers(text, f"{prefix}[{index}].{key}", out)


def _folder_numbers(folder: Path, label: str, out: dict[str, float]) -> None:
    """The numbers of every JSON and CSV file in ``folder`` (the cache and timeseries aside:
    the runs' responses are in runs.csv, a run's series in its metrics)."""
    for path in sorted(folder.rglob("*")):
        relative = path.relative_to(folder).as_posix()
        if relative.startswith("cache/") or path.name == "timeseries.csv":
            continue
        if path.suffix == ".json":
            document = json.loads(path.read_text(encoding="utf-8"))
            found: dict[str, float] = {}
            _numbers(document, f"{label}/{relative}", found)
            out.update({k: v for k, v in found.items() if not any(word in k for word in VOLATILE)})
        elif path.suffix == ".csv":
            _csv_numbers(path, f"{label}/{relative}", out)


def _en50318_run() -> dict[str, float]:
    # deferred: the model loads after the CLI runs, in this process only for this run
    from panto_doe.model import RunConditions, load_parameter_set, simulate
    from panto_doe.model.evaluate import flatten_metrics

    parameters = load_parameter_set("en50318_2002_reference")
    result = simulate(parameters, RunConditions(speed_kmh=250.0, n_spans=5))
    return {f"en50318/{k}": float(v) for k, v in flatten_metrics(result.metrics).items()}


#: Candidates of the cheap line test: the hidden one and a rival (each candidate fit on a line
#: test is a batch of simulations).
LINE_CANDIDATES = ["aero_uplift", "catenary_damping"]
#: The driven records: the positioning axis of the tests (inverse dynamics) and a spring
#: with a hidden cubic term (output error); short records, fixed seeds.
AXIS_SAMPLES = 4000
SPRING = {
    "mass_kg": 2.0,
    "stiffness_N_per_m": 2000.0,
    "viscous_damping_Ns_per_m": 20.0,
    "friction_N": 0.0,
}


def _write_driven(folder: Path, name: str, table: dict, doc: dict) -> Path:
    # deferred: the measurement tools load after the study runs
    import pandas as pd
    import yaml

    pd.DataFrame(table).to_csv(folder / f"{name}.csv", index=False)
    path = folder / f"{name}.yaml"
    document = {"kind": "driven", "data": f"{name}.csv", **doc}
    path.write_text(yaml.safe_dump(document), encoding="utf-8")
    return path


def _axis_experiment(folder: Path) -> Path:
    """The positioning axis of tests/discrepancy (Coulomb friction hidden), inverse dynamics."""
    # deferred: the generator is a test helper, importable from its folder
    sys.path.insert(0, str(Path(__file__).parents[1] / "tests" / "discrepancy"))
    import positioning_axis as axis

    record = axis.record(axis.Axis(), 7, n=AXIS_SAMPLES)
    table = {c: record[c] for c in ("time_s", "force_N", "position_m")}
    system = {**SPRING, "mass_kg": 90.0, "stiffness_N_per_m": 0.0}
    system["viscous_damping_Ns_per_m"] = 150.0
    doc = {
        "system": system,
        "refit": ["mass_kg", "viscous_damping_Ns_per_m"],
        "sensor": {"bias_fraction": 0.02, "drift_fraction": 0.0},
    }
    return _write_driven(folder, "axis", table, doc)


def _spring_experiment(folder: Path) -> Path:
    """A spring with a hidden cubic term (the driven generator), output error."""
    # deferred: numpy and the generator (a module of scripts/) load after the study runs
    import numpy as np

    sys.path.insert(0, str(Path(__file__).parents[1] / "scripts"))
    from generators.driven_generator import TrueSystem, generate, multisine

    rng = np.random.default_rng(5)
    truth = TrueSystem(**SPRING, progressive_stiffness_N_per_m3=8e4)
    rec = generate(truth, multisine(rng, 0.5, 15.0, 50.0), 2.0, 500.0, rng, 0.003, 0.0005)
    table = {"time_s": rec.t, "force_N": rec.u, "position_m": rec.x}
    doc = {
        "method": "output_error",
        "system": SPRING,
        "refit": ["mass_kg", "stiffness_N_per_m", "viscous_damping_Ns_per_m"],
        "sensor": {"bias_fraction": 0.01, "drift_fraction": 0.005},
    }
    return _write_driven(folder, "spring", table, doc)


def _line_experiment(folder: Path) -> Path:
    """The shipped line test (two speeds, three spans) with two candidates."""
    # deferred: yaml loads after the study runs
    import yaml

    from panto_doe.resources import shipped_experiments

    shipped = shipped_experiments()["line_test_aero_uplift"]
    doc = yaml.safe_load(shipped.read_text(encoding="utf-8"))
    for run in doc["runs"]:
        run["data"] = str((shipped.parent / run["data"]).resolve())
    doc["candidates"] = LINE_CANDIDATES
    path = folder / "line_test.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return path


def _discrepancy_runs(folder: Path, out: dict[str, float]) -> None:
    """``panto-doe discrepancy`` on one cheap experiment of each kind: the shipped free decay
    and force-displacement examples, a line test, two driven records (both methods)."""
    inputs = folder / "discrepancy_inputs"
    inputs.mkdir()
    experiments = {
        "free_decay_friction": "free_decay_friction",
        "force_displacement_end_stop": "force_displacement_end_stop",
        "driven_axis": str(_axis_experiment(inputs)),
        "driven_spring": str(_spring_experiment(inputs)),
        "line_test": str(_line_experiment(inputs)),
    }
    for label, experiment in experiments.items():
        result = folder / label
        _cli("discrepancy", experiment, "--out", str(result))
        _folder_numbers(result, f"discrepancy/{label}", out)


def measure(folder: Path, discrepancy_only: bool = False) -> dict[str, float]:
    """Every number of the runs (their results folders written under ``folder``), by name
    (``discrepancy_only``: the discrepancy runs alone)."""
    out: dict[str, float] = {}
    if discrepancy_only:
        _discrepancy_runs(folder, out)
        return out
    study, single = folder / "quick", folder / "simulate"
    _cli("run", "quick_check", "--out", str(study), "--workers", "1")
    _cli("simulate", "--speed", "220", "--spans", "5", "--out", str(single))
    _folder_numbers(study, "quick_check", out)
    _folder_numbers(single, "simulate", out)
    out.update(_en50318_run())
    _discrepancy_runs(folder, out)
    return out


def differences(
    before: dict[str, float], after: dict[str, float], new_files: tuple[str, ...] = ()
) -> list[str]:
    """Names missing on one side or differing by more than the tolerance; the numbers of a
    file named in ``new_files`` (one the changed checkout adds) may be on the after side
    only."""
    added = set(after) - set(before)
    lines = [f"only before: {k}" for k in sorted(set(before) - set(after))]
    lines += [
        f"only after: {k}"
        for k in sorted(added)
        if not any(f"/{name}[" in k or f"/{name}." in k for name in new_files)
    ]
    for key in sorted(set(before) & set(after)):
        a, b = before[key], after[key]
        same_nan = math.isnan(a) and math.isnan(b)
        if not same_nan and abs(a - b) > RELATIVE_TOLERANCE * max(abs(a), abs(b)):
            lines.append(f"{key}: {a!r} -> {b!r}")
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", type=Path, help="write the numbers to this JSON file")
    group.add_argument("--against", type=Path, help="compare the numbers with this JSON file")
    parser.add_argument("--keep", type=Path, help="keep the results folders here (new folder)")
    parser.add_argument(
        "--new-file",
        action="append",
        default=[],
        help="a file the changed checkout adds (e.g. criteria.csv): its numbers are listed, "
        "not counted as a difference (repeatable)",
    )
    parser.add_argument(
        "--discrepancy-only", action="store_true", help="the discrepancy runs alone"
    )
    args = parser.parse_args()
    if args.keep:
        args.keep.mkdir(parents=True)
        numbers = measure(args.keep, args.discrepancy_only)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            numbers = measure(Path(tmp), args.discrepancy_only)
    if args.write:
        args.write.write_text(json.dumps(numbers, indent=1, sort_keys=True), encoding="utf-8")
        print(f"{len(numbers)} numbers written to {args.write}")
        return 0
    before = json.loads(args.against.read_text(encoding="utf-8"))
    lines = differences(before, numbers, tuple(args.new_file))
    common = len(set(before) & set(numbers))
    added = len(set(numbers) - set(before))
    print(
        "\n".join(lines)
        if lines
        else f"{common} numbers agree to {RELATIVE_TOLERANCE} relative; {added} new "
        f"(in {', '.join(args.new_file) or 'no new file'})"
    )
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
