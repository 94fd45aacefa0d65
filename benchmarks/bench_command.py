"""Whole-process cost of ``panto-doe simulate``: where the time goes besides the simulation.

Each repeat starts a fresh interpreter that runs the command's own code (the executable's
entry point ``panto_doe.cli.console_main`` with ``simulate ...`` as its arguments) with
timers wrapped around its stages:

==========  ==============================================================================
startup     interpreter start and ``import panto_doe.cli`` (what every command pays)
prepare     the command's lazy imports, option parsing, loading the parameter set
build       assembling the Exudyn system (``build_model``)
solve       the time integration and reading the sensors (``run_model``)
metrics     the statistics of the evaluation window
write       ``timeseries`` and ``metrics.json``
figure      the contact-force figure
exit        the rest until the process has ended (including interpreter shutdown)
==========  ==============================================================================

Every stage is CPU time of the child (``time.process_time``; the total from the
operating system's accounting of the ended process), median over the repeats; wall times
are printed beside them. The machine is shared, so wall time also counts waiting for a
core. ``fixed cost`` = total − build − solve: what the command costs beyond the simulation
(target ≤ 0.5 s). Each run's stdout and stderr are searched for Exudyn's import banner.

Usage::

    python benchmarks/bench_command.py                  # 5 repeats, 220 km/h, 12 spans
    python benchmarks/bench_command.py --repeats 3 -- --spans 3 --figure none
    python benchmarks/bench_command.py --baseline /tmp/old   # side by side with an older tree

``--baseline`` runs a tree exported from an earlier commit (``git archive COMMIT src | tar
-x -C /tmp/old``), alternating with this one, so both see the same load; it must define
``panto_doe.study.tools.write_run`` and ``write_run_figure`` (the stages timed here).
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

STAGES = ("startup", "prepare", "build", "solve", "metrics", "write", "figure", "exit")
#: (module, function) wrapped by the child; a stage lasts from its start to its end.
WRAPPED = {
    "build": ("panto_doe.model.simulate", "build_model"),
    "solve": ("panto_doe.model.simulate", "run_model"),
    "write": ("panto_doe.study.tools", "write_run"),
    "figure": ("panto_doe.study.tools", "write_run_figure"),
}
BANNER = "Imported exudyn"


def child(report: str, argv: list[str]) -> None:
    """Run ``panto-doe simulate argv`` with stage timers; write the marks to ``report``."""
    import importlib

    marks: list[tuple[str, float, float]] = []

    def mark(name: str) -> None:
        marks.append((name, time.process_time(), time.perf_counter()))

    import panto_doe.cli as cli

    mark("startup")
    for stage, (module_name, name) in WRAPPED.items():
        module = importlib.import_module(module_name)
        setattr(module, name, _timed(getattr(module, name), stage, mark))
    sys.argv = ["panto-doe", "simulate", *argv]
    # What the panto-doe executable runs; a baseline tree from before console_main: main.
    code = getattr(cli, "console_main", cli.main)()
    mark("end")
    Path(report).write_text(json.dumps({"code": code, "marks": marks}))


def _timed(fn: Callable[..., Any], stage: str, mark: Callable[[str], None]) -> Callable[..., Any]:
    """``fn`` with ``mark`` called at its start and end (``stage:start``, ``stage:end``)."""

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        mark(f"{stage}:start")
        try:
            return fn(*args, **kwargs)
        finally:
            mark(f"{stage}:end")

    return wrapper


def _stages(marks: list[list], total_cpu_s: float, total_wall_s: float) -> dict[str, tuple]:
    """(CPU, wall) per stage from the child's marks and the OS totals of the process."""
    at = {name: (cpu, wall) for name, cpu, wall in marks}

    def span(a: str, b: str) -> tuple[float, float]:
        return at[b][0] - at[a][0], at[b][1] - at[a][1]

    out = {"startup": (at["startup"][0], float("nan"))}
    out["prepare"] = span("startup", "build:start")
    out["build"] = span("build:start", "build:end")
    out["solve"] = span("solve:start", "solve:end")
    out["metrics"] = span("solve:end", "write:start")
    out["write"] = span("write:start", "write:end")
    if "figure:start" in at:
        out["figure"] = span("figure:start", "figure:end")
        last = "figure:end"
    else:
        out["figure"] = (0.0, 0.0)
        last = "write:end"
    tail = span(last, "end")
    out["exit"] = (total_cpu_s - at["end"][0] + tail[0], float("nan"))
    out["total"] = (total_cpu_s, total_wall_s)
    return out


def measure(argv: list[str], src: str | None = None) -> dict[str, Any]:
    """One fresh-process run of the command (of the source tree ``src``, default: the
    installed package): its stage times, the files written and whether a banner was seen."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(Path(src, "src")), env.get("PYTHONPATH", "")])
    cpu_before_s = _children_cpu_s()
    with tempfile.TemporaryDirectory() as folder:
        report = Path(folder) / "marks.json"
        command = [sys.executable, __file__, "--child", str(report), "--"]
        command += [*argv, "--out", str(Path(folder) / "out"), "--quiet"]
        start = time.perf_counter()
        proc = subprocess.run(command, capture_output=True, text=True, env=env)
        wall_s = time.perf_counter() - start
        cpu_s = _children_cpu_s()
        child_report = json.loads(report.read_text()) if proc.returncode == 0 else {}
        code = child_report.get("code", proc.returncode)
        if code != 0:  # the child process ends 0 even when the command returned an error
            raise SystemExit(f"simulate failed (exit code {code}):\n{proc.stderr}")
        marks = child_report["marks"]
        sizes = {p.name: p.stat().st_size for p in (Path(folder) / "out").iterdir()}
    result: dict[str, Any] = _stages(marks, cpu_s - cpu_before_s, wall_s)
    result["files"] = sizes
    result["banner"] = BANNER in proc.stdout + proc.stderr
    return result


def _children_cpu_s() -> float:
    """User + system CPU time of all ended children of this process so far."""
    times = os.times()
    return times.children_user + times.children_system


def _fixed(run: dict[str, Any], column: int) -> float:
    """What a run cost beyond the simulation: total − build − solve (0: CPU, 1: wall)."""
    return run["total"][column] - run["build"][column] - run["solve"][column]


def _table(columns: dict[str, list[dict[str, Any]]]) -> None:
    """Print the median CPU (and wall) time of each stage for each column of runs."""
    names = list(columns)
    head = "".join(f"{name + ' CPU':>14}{name + ' wall':>14}" for name in names)
    print(f"{'stage':<10}{head}" + ("   CPU ratio" if len(names) == 2 else ""))
    for stage in (*STAGES, "total", "fixed"):
        cells, cpus = "", []
        for runs in columns.values():
            if stage == "fixed":
                cpu, walls = (statistics.median(_fixed(r, c) for r in runs) for c in (0, 1))
            else:
                cpu = statistics.median(r[stage][0] for r in runs)
                walls = statistics.median(r[stage][1] for r in runs)
            cpus.append(cpu)
            cells += f"{cpu:14.3f}" + ("" if walls != walls else f"{walls:14.3f}").rjust(14)
        ratio = f"{cpus[1] / cpus[0]:10.2f}x" if len(cpus) == 2 and cpus[0] > 0 else ""
        print(f"{stage:<10}{cells}{ratio}")


def main() -> None:
    """Print the median stage split of ``--repeats`` fresh-process runs."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--speed", type=float, default=220.0)
    parser.add_argument(
        "--baseline",
        metavar="TREE",
        help="also run the source tree TREE (holding src/panto_doe), alternating with this one",
    )
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("simulate_args", nargs="*", help="extra options of simulate")
    args = parser.parse_args()
    if args.child:
        child(args.child, args.simulate_args)
        return
    argv = ["--speed", f"{args.speed:g}", *args.simulate_args]
    columns: dict[str, list[dict[str, Any]]] = {"now": []}
    if args.baseline:
        columns = {"baseline": [], "now": []}
    for _ in range(args.repeats):
        for name in columns:
            columns[name].append(measure(argv, args.baseline if name == "baseline" else None))
    print(f"panto-doe simulate {' '.join(argv)}: {args.repeats} fresh processes each")
    for name, runs in columns.items():
        banners = sum(r["banner"] for r in runs)
        files = ", ".join(f"{k} {v / 1e3:.0f} kB" for k, v in sorted(runs[0]["files"].items()))
        print(f"{name}: Exudyn import banner in {banners} of {len(runs)} runs; files: {files}")
    print("median time [s]; fixed = total - build - solve (target <= 0.5 s)")
    _table(columns)


if __name__ == "__main__":
    main()
