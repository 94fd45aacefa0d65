"""Same numbers before and after a refactor: the quick study, two single runs, their results.

Runs the shipped study ``quick_check`` (design, runs, analysis, report) and ``panto-doe
simulate`` (the default WBL88 set on the lumped line), and one run of the EN 50318 reference
set (the lumped-mass pantograph on the finite-element line) through the API; gathers every
number of their results (``runs.csv``, every JSON and CSV file of the analysis,
``metrics.json``) and writes them as one JSON file, or compares them with such a file.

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


def measure(folder: Path) -> dict[str, float]:
    """Every number of the runs (their results folders written under ``folder``), by name."""
    out: dict[str, float] = {}
    study, single = folder / "quick", folder / "simulate"
    _cli("run", "quick_check", "--out", str(study), "--workers", "1")
    _cli("simulate", "--speed", "220", "--spans", "5", "--out", str(single))
    _folder_numbers(study, "quick_check", out)
    _folder_numbers(single, "simulate", out)
    out.update(_en50318_run())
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
    args = parser.parse_args()
    if args.keep:
        args.keep.mkdir(parents=True)
        numbers = measure(args.keep)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            numbers = measure(Path(tmp))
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
