"""Wall and CPU time of ``panto-doe run STUDY --workers W`` from a cache-less start.

Each repeat runs the command's entry point in a fresh interpreter with a new, empty results
folder, and times its pipeline stages (design, runs, kept time series, analysis, report)
plus the time spent inside ``Figure.savefig`` (every figure of the analysis and the report
is written through it). From the operating system's accounting of the ended process:

- *parent CPU*: the ``panto-doe`` process itself (design, result handling, analysis, report);
- *worker CPU*: its worker processes (start-up, imports, the runs), ``children CPU − parent``;
- *per run*: worker CPU ÷ runs, and the median ``wall_time_s`` the workers measured per run;
- *parallel efficiency*: worker CPU ÷ (W × wall time of the runs stage), i.e. how much of
  the W cores the runs stage kept busy (1.0 = all of them, all the time).

The machine is shared: wall time counts waiting for a core, so compare the CPU columns, and
compare trees side by side (``--baseline``, alternating runs) rather than across sessions.

Usage::

    python benchmarks/bench_study.py                                   # reference study, 3 x
    python benchmarks/bench_study.py --study quick_check --repeats 2
    python benchmarks/bench_study.py --baseline /tmp/old               # beside an older tree

``--baseline`` takes a tree exported from an earlier commit (``git archive COMMIT src |
tar -x -C /tmp/old``).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

#: Pipeline stages timed in the child: (module, function) → stage.
WRAPPED = {
    ("panto_doe.study.pipeline", "_write_design"): "design",
    ("panto_doe.study.pipeline", "execute"): "runs",
    ("panto_doe.study.pipeline", "keep_timeseries"): "timeseries",
    ("panto_doe.study.pipeline", "analyse"): "analysis",
    ("panto_doe.report", "build_report"): "report",
}
STAGES = ("design", "runs", "timeseries", "analysis", "report")


def child(report: str, argv: list[str]) -> None:
    """Run ``panto-doe run argv`` with stage timers; write the timings to ``report``."""
    import importlib

    from matplotlib.figure import Figure

    spent: dict[str, float] = dict.fromkeys((*STAGES, "savefig"), 0.0)
    for (module_name, name), stage in WRAPPED.items():
        module = importlib.import_module(module_name)
        setattr(module, name, _timed(getattr(module, name), stage, spent))
    Figure.savefig = _timed(Figure.savefig, "savefig", spent)  # type: ignore[method-assign]
    import panto_doe.cli as cli

    sys.argv = ["panto-doe", "run", *argv]
    start = time.perf_counter()
    code = getattr(cli, "console_main", cli.main)()
    spent["total"] = time.perf_counter() - start
    Path(report).write_text(json.dumps({"code": code, "wall": spent, "cpu": time.process_time()}))


def _timed(fn: Callable[..., Any], stage: str, spent: dict[str, float]) -> Callable[..., Any]:
    """``fn`` adding its wall time to ``spent[stage]``."""

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            spent[stage] += time.perf_counter() - start

    return wrapper


def measure(study: str, workers: int, src: str | None) -> dict[str, float]:
    """One cache-less run of the study (tree ``src``, default the installed package)."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(Path(src, "src")), env.get("PYTHONPATH", "")])
    before = os.times()
    with tempfile.TemporaryDirectory() as folder:
        out, report = Path(folder) / "out", Path(folder) / "timings.json"
        argv = [study, "--workers", str(workers), "--out", str(out), "-q"]
        command = [sys.executable, __file__, "--child", str(report), "--", *argv]
        start = time.perf_counter()
        proc = subprocess.run(command, capture_output=True, text=True, env=env)
        wall_s = time.perf_counter() - start
        after = os.times()
        if proc.returncode != 0:
            raise SystemExit(f"the study failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
        timings = json.loads(report.read_text())
        runs = pd.read_csv(out / "runs.csv")
    cpu_s = sum(
        getattr(after, f) - getattr(before, f) for f in ("children_user", "children_system")
    )
    worker_cpu_s = cpu_s - timings["cpu"]
    result = {f"{stage} wall": timings["wall"][stage] for stage in (*STAGES, "savefig")}
    result.update(
        {
            "process wall": wall_s,
            "parent CPU": timings["cpu"],
            "worker CPU": worker_cpu_s,
            "per-run CPU": worker_cpu_s / len(runs),
            "per-run wall (worker)": float(runs["wall_time_s"].median()),
            "efficiency": worker_cpu_s / (workers * timings["wall"]["runs"]),
            "runs": float(len(runs)),
        }
    )
    return result


def main() -> None:
    """Print the medians of ``--repeats`` cache-less runs (and of a baseline tree)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", default="larsson_drugge_table3")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--baseline", metavar="TREE", help="older source tree, alternating")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("run_args", nargs="*", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.child, args.run_args)
        return
    trees = {"baseline": args.baseline, "now": None} if args.baseline else {"now": None}
    results: dict[str, list[dict[str, float]]] = {name: [] for name in trees}
    for _ in range(args.repeats):
        for name, src in trees.items():
            results[name].append(measure(args.study, args.workers, src))
    print(f"panto-doe run {args.study} --workers {args.workers}: {args.repeats} cache-less runs")
    print(f"{'median [s]':<22}" + "".join(f"{name:>12}" for name in trees))
    for key in results["now"][0]:
        cells = "".join(f"{statistics.median(r[key] for r in rs):12.3f}" for rs in results.values())
        print(f"{key:<22}{cells}")


if __name__ == "__main__":
    main()
