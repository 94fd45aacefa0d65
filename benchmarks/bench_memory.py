"""Memory of a long batch: RSS of the parent and of the workers over 1000 runs (Linux).

Two workloads through ``run_batch`` (local backend, ``--workers`` processes, a cache folder):

``cheap``  ``--runs`` calls (default 1000) of a function that allocates and drops a 1 MB
           array and returns a few numbers (the runner's own cost per run);
``model``  ``--model-runs`` short model runs (default 200; 3 spans at 220 km/h, h = 1e-3 s,
           a different suspension stiffness each, so no two share a cache entry).

Each run reports the RSS of the worker process that ran it (``VmRSS`` of
``/proc/self/status``), so the table holds the workers' memory run by run. A thread of the
parent counts the entries in the cache folder while the batch runs and reads the parent's
own RSS when the count reaches 10, 100, 500, 1000 runs: the entries appearing one by one
show that each result is written to disk as its run ends. Printed: parent and worker RSS
at those runs (and at the last), and the growth per run from the second to the last.

Usage::

    python benchmarks/bench_memory.py                        # 1000 cheap + 200 model runs
    python benchmarks/bench_memory.py --model-runs 0         # the cheap workload only
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

CHECKPOINTS = (10, 100, 500, 1000)
#: How often the parent's sampler counts the cache entries.
_POLL_S = 0.01


def rss_mb() -> float:
    """Resident set size of this process [MB] (Linux ``/proc/self/status``)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return float(line.split()[1]) / 1024.0
    raise RuntimeError("no VmRSS in /proc/self/status (Linux only)")


def cheap_run(inputs: dict[str, Any]) -> dict[str, float]:
    """Allocate and drop a 1 MB array; return a checksum and this worker's RSS."""
    block = np.full(131_072, float(inputs["i"]))
    return {"checksum": float(block.sum()), "worker_rss_MB": rss_mb()}


def model_run(inputs: dict[str, Any]) -> dict[str, float]:
    """One model run (``panto_doe.model.evaluate``) plus this worker's RSS after it."""
    from panto_doe.model import evaluate

    return {**evaluate(inputs), "worker_rss_MB": rss_mb()}


class ParentSampler(threading.Thread):
    """Reads the parent's RSS when the cache folder first holds each checkpoint's entries."""

    def __init__(self, cache_dir: Path, checkpoints: list[int]) -> None:
        super().__init__(daemon=True)
        self.cache_dir, self.pending = cache_dir, list(checkpoints)
        self.rss: dict[int, float] = {}
        self.done = threading.Event()

    def run(self) -> None:
        while self.pending and not self.done.is_set():
            count = len(list(self.cache_dir.glob("*.json"))) if self.cache_dir.is_dir() else 0
            while self.pending and count >= self.pending[0]:
                self.rss[self.pending.pop(0)] = rss_mb()
            time.sleep(_POLL_S)


def batch(fn: Any, runs: list[dict[str, Any]], workers: int) -> None:
    """Run ``runs`` through ``fn`` with a cache; print RSS at the checkpoints."""
    from panto_doe.doe.runner import run_batch

    checkpoints = [c for c in CHECKPOINTS if c < len(runs)] + [len(runs)]
    with tempfile.TemporaryDirectory() as folder:
        cache_dir = Path(folder) / "cache"
        sampler = ParentSampler(cache_dir, checkpoints)
        sampler.start()
        start = time.perf_counter()
        table = run_batch(fn, runs, workers=workers, cache_dir=cache_dir, progress=False)
        wall_s = time.perf_counter() - start
        sampler.done.set()
        sampler.join()
        entries = len(list(cache_dir.glob("*.json")))
    if set(table["status"]) != {"ok"}:
        raise SystemExit(f"runs failed:\n{table.loc[table['status'] != 'ok', 'error']}")
    worker = table["worker_rss_MB"].to_numpy()
    print(
        f"{fn.__name__}: {len(runs)} runs on {workers} workers in {wall_s:.1f} s wall, "
        f"{entries} cache entries written; parent RSS after the table: {rss_mb():.1f} MB"
    )
    print(f"{'run':>6} {'parent RSS [MB]':>16} {'worker RSS [MB]':>16}")
    for run in checkpoints:
        parent = sampler.rss.get(run, float("nan"))
        print(f"{run:6d} {parent:16.1f} {worker[run - 1]:16.1f}")
    if len(checkpoints) >= 3:
        first, last = checkpoints[1], checkpoints[-1]
        per_run = 1024.0 / (last - first)
        parent_growth = (sampler.rss.get(last, np.nan) - sampler.rss.get(first, np.nan)) * per_run
        worker_growth = (worker[last - 1] - worker[first - 1]) * per_run
        print(
            f"growth per run from run {first} to {last}: parent {parent_growth:+.1f} kB, "
            f"worker {worker_growth:+.1f} kB (worker: the process that ran that run)"
        )


def main() -> None:
    """Both workloads, as chosen on the command line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--model-runs", type=int, default=200)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    this = sys.modules[__name__]  # fn must be importable by workers: this module, not __main__
    if args.runs:
        batch(this.cheap_run, [{"i": i} for i in range(args.runs)], args.workers)
    if args.model_runs:
        run = {"speed_kmh": 220.0, "n_spans": 3, "eval_spans": [1, 2], "time_step_s": 1e-3}
        stiffness = np.linspace(950.0, 1250.0, args.model_runs)
        runs = [
            {"overrides": {"head_suspension.stiffness_N_per_m": float(k)}, "run": run}
            for k in stiffness
        ]
        batch(this.model_run, runs, args.workers)


if __name__ == "__main__":
    # Workers import the run functions by module name: make this file importable as
    # ``bench_memory`` (for us and, through sys.path, for the workers) and run it from there.
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import bench_memory

    bench_memory.main()
