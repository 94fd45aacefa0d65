"""CPU of a study's analysis stage, its responses one after the other or on forked processes.

The reference study (``larsson_drugge_table3``, 3 responses, 5 figures each) is designed into
a temporary folder and given responses without simulating (``seeded_runs`` of
``tests/study/test_parallel_analysis.py``: the paper's Table 3 values); then its analysis is run
``--repeats`` times for each number of workers, alternating, in this process after the
imports a study has made by then. CPU = this process + its ended children (the forked
analysis processes), medians; wall time beside it (on a shared machine it counts waiting).

Usage::

    python benchmarks/bench_analysis.py --repeats 5
"""

from __future__ import annotations

import argparse
import importlib.util
import resource
import statistics
import tempfile
import time
from pathlib import Path

import pandas as pd

import panto_doe.doe.analysis  # imported during the runs of a study
import panto_doe.report.html  # noqa: F401
from panto_doe.study import design, validate
from panto_doe.study.analysis import analyse

STUDY = Path(__file__).parents[1] / "studies" / "larsson_drugge_table3.yaml"


def cpu_s() -> float:
    """CPU of this process and its ended children."""
    own, children = (
        resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
    )
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def seeded_runs(folder: Path) -> pd.DataFrame:
    """The runs of ``tests/study/test_parallel_analysis.py`` (loaded from that file)."""
    path = Path(__file__).parents[1] / "tests" / "study" / "test_parallel_analysis.py"
    spec = importlib.util.spec_from_file_location("test_parallel_analysis", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.seeded_runs(folder)


def once(folder: Path, workers: int) -> tuple[float, float]:
    """(CPU, wall) of one analysis of the study in ``folder`` with ``workers``."""
    runs = seeded_runs(folder)
    loaded, table = validate(STUDY)
    cpu, wall = cpu_s(), time.perf_counter()
    analyse(loaded, folder, runs, table, workers=workers)
    return cpu_s() - cpu, time.perf_counter() - wall


def main() -> None:
    """Print the median CPU and wall time per number of workers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2, 3])
    args = parser.parse_args()
    times: dict[int, list[tuple[float, float]]] = {w: [] for w in args.workers}
    with tempfile.TemporaryDirectory() as temporary:
        folder = design(STUDY, Path(temporary) / "t3")
        for _ in range(args.repeats):
            for workers in args.workers:
                times[workers].append(once(folder, workers))
    print(f"analysis of {STUDY.stem} (3 responses), {args.repeats} repeats, medians")
    print(f"{'workers':<10}{'CPU [s]':>10}{'wall [s]':>10}{'CPU ratio':>11}")
    first = statistics.median(c for c, _ in times[args.workers[0]])
    for workers, xs in times.items():
        cpu, wall = (statistics.median(x[i] for x in xs) for i in (0, 1))
        print(f"{workers:<10}{cpu:10.2f}{wall:10.2f}{cpu / first:11.2f}")


if __name__ == "__main__":
    main()
