"""Wall and CPU time of ``panto-doe run STUDY --workers W`` from a cache-less start.

Each repeat runs the command's entry point in a fresh interpreter with a new, empty results
folder, and times its pipeline stages (design, runs, kept time series, analysis, report)
plus the time spent inside ``Figure.savefig`` (every figure of the analysis and the report
is written through it). From the operating system's accounting of the ended process:

- *parent CPU*: the ``panto-doe`` process itself (design, result handling, analysis, report);
- *worker CPU*: its worker processes (start-up, imports, the runs): the CPU of the children
  that ended during the runs stage (workers started before it end in it too);
- *other child CPU*: the other children (the forked analysis processes), and per stage
  ``STAGE child CPU`` beside ``STAGE CPU`` (this process) and ``STAGE wall``;
- *per run*: worker CPU ÷ runs, and the median ``wall_time_s`` the workers measured per run;
- *parallel efficiency*: worker CPU ÷ (W × wall time of the runs stage), i.e. how much of
  the W cores the runs stage kept busy (1.0 = all of them, all the time).

The machine is shared: wall time counts waiting for a core, so compare the CPU columns, and
compare trees side by side (``--baseline``, alternating runs) rather than across sessions.

Usage::

    python benchmarks/bench_study.py                                   # reference study, 3 x
    python benchmarks/bench_study.py --study quick_check --repeats 2
    python benchmarks/bench_study.py --baseline /tmp/old               # beside an older tree
    python benchmarks/bench_study.py --baseline /tmp/old --save t3.json  # keep the numbers
    python benchmarks/bench_study.py --show t3.json                    # print them again

``--baseline`` takes a tree exported from an earlier commit (``git archive COMMIT src studies |
tar -x -C /tmp/old``); a study given by name is then read from that tree's ``studies/``.
"""

from __future__ import annotations

import argparse
import importlib.abc
import importlib.util
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

#: Pipeline stages timed in the child: (module, function) → stage. Each is wrapped when its
#: module is first imported (:class:`_WrapOnImport`), so the benchmark changes nothing of
#: when the command imports what (matplotlib during the runs, say).
WRAPPED = {
    ("panto_doe.study.pipeline", "_write_design"): "design",
    ("panto_doe.study.pipeline", "execute"): "runs",
    ("panto_doe.study.pipeline", "keep_timeseries"): "timeseries",
    ("panto_doe.study.pipeline", "analyse"): "analysis",
    ("panto_doe.report.html", "build_report"): "report",
    ("matplotlib.figure", "Figure.savefig"): "savefig",
}
STAGES = ("design", "runs", "timeseries", "analysis", "report")


class _WrapOnImport(importlib.abc.MetaPathFinder):
    """Wrap the functions of :data:`WRAPPED` right after their module has been executed."""

    def __init__(self, spent: dict[str, dict[str, float]]) -> None:
        self.spent = spent
        self.modules = {module for module, _ in WRAPPED}

    def find_spec(self, name: str, path: Any, target: Any = None) -> Any:
        if name not in self.modules:
            return None
        self.modules.discard(name)  # the finders below find it; no recursion
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        execute = spec.loader.exec_module

        def exec_module(module: Any) -> None:
            execute(module)
            for (module_name, dotted), stage in WRAPPED.items():
                if module_name == name:
                    owner_name, _, attribute = dotted.rpartition(".")
                    owner = getattr(module, owner_name) if owner_name else module
                    wrapped = _timed(getattr(owner, attribute), stage, self.spent)
                    setattr(owner, attribute, wrapped)

        spec.loader.exec_module = exec_module  # type: ignore[method-assign]
        return spec


def child(report: str, argv: list[str]) -> None:
    """Run ``panto-doe run argv`` with stage timers; write the timings to ``report``."""
    spent: dict[str, dict[str, float]] = {
        clock: dict.fromkeys((*STAGES, "savefig"), 0.0) for clock in CLOCKS
    }
    sys.meta_path.insert(0, _WrapOnImport(spent))
    import panto_doe.cli as cli

    sys.argv = ["panto-doe", "run", *argv]
    start = time.perf_counter()
    code = getattr(cli, "console_main", cli.main)()
    spent["wall"]["total"] = time.perf_counter() - start
    Path(report).write_text(json.dumps({"code": code, **spent, "total cpu": time.process_time()}))


#: Clocks read around each stage: wall, this process's CPU, its ended children's CPU
#: (worker processes, forked analysis processes).
CLOCKS: dict[str, Callable[[], float]] = {
    "wall": time.perf_counter,
    "cpu": time.process_time,
    "children cpu": lambda: sum(resource.getrusage(resource.RUSAGE_CHILDREN)[:2]),
}


def _timed(
    fn: Callable[..., Any], stage: str, spent: dict[str, dict[str, float]]
) -> Callable[..., Any]:
    """``fn`` adding the time of each clock it took to ``spent[clock][stage]``."""

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = {clock: read() for clock, read in CLOCKS.items()}
        try:
            return fn(*args, **kwargs)
        finally:
            for clock, read in CLOCKS.items():
                spent[clock][stage] += read() - start[clock]

    return wrapper


def measure(study: str, workers: int, src: str | None) -> dict[str, float]:
    """One cache-less run of the study (tree ``src``, default the installed package)."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(Path(src, "src")), env.get("PYTHONPATH", "")])
        # A study named by the baseline tree is its own file: by name, the package's
        # resources would give today's file (its settings, e.g. the default step, differ).
        own = Path(src, "studies", f"{study}.yaml")
        study = str(own) if own.is_file() else study
    load_before = os.getloadavg()[0]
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
    children_s = cpu_s - timings["total cpu"]
    worker_cpu_s = timings["children cpu"]["runs"]
    result = {"load average (1 min)": load_before}
    for clock, label in (("wall", "wall"), ("cpu", "CPU"), ("children cpu", "child CPU")):
        result.update({f"{stage} {label}": timings[clock][stage] for stage in STAGES})
    result.update(
        {
            "savefig wall": timings["wall"]["savefig"],
            "process wall": wall_s,
            "parent CPU": timings["total cpu"],
            "worker CPU": worker_cpu_s,
            "other child CPU": children_s - worker_cpu_s,
            "total CPU": cpu_s,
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
    parser.add_argument("--tree", metavar="TREE", help="the tree of 'now' (default: installed)")
    parser.add_argument("--save", metavar="JSON", help="also write every repeat's numbers here")
    parser.add_argument("--show", metavar="JSON", help="print the table of a --save file")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("run_args", nargs="*", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.child, args.run_args)
        return
    if args.show:
        print_table(json.loads(Path(args.show).read_text()))
        return
    trees = {"baseline": args.baseline, "now": args.tree} if args.baseline else {"now": args.tree}
    saved: dict[str, Any] = {"study": args.study, "workers": args.workers, "results": {}}
    results: dict[str, list[dict[str, float]]] = saved["results"]
    results.update({name: [] for name in trees})
    for _ in range(args.repeats):
        for name, src in trees.items():
            results[name].append(measure(args.study, args.workers, src))
            if args.save:  # after every run: a long benchmark can be read while it goes on
                Path(args.save).write_text(json.dumps(saved, indent=1))
    print_table(saved)


def print_table(saved: dict[str, Any]) -> None:
    """Medians of every number per tree, and now ÷ baseline."""
    results = saved["results"]
    repeats = min(len(rs) for rs in results.values())
    print(f"panto-doe run {saved['study']} --workers {saved['workers']}: {repeats} cache-less runs")
    ratio = "baseline" in results
    print(f"{'median [s]':<26}" + "".join(f"{n:>10}" for n in results) + ("   ratio" * ratio))
    for key in results["now"][0]:
        medians = [statistics.median(r[key] for r in rs[:repeats]) for rs in results.values()]
        cells = "".join(f"{m:10.2f}" for m in medians)
        if ratio:
            cells += f"{medians[1] / medians[0]:8.2f}" if medians[0] else "       —"
        print(f"{key:<26}{cells}")


if __name__ == "__main__":
    main()
