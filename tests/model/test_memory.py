"""(e) Memory: systems built and run in a row must not grow the process (SC.Reset())."""

from __future__ import annotations

import gc
from pathlib import Path

import pytest

from panto_doe.model import RunConditions, load_parameter_set, simulate

#: 40 runs: the leak without SC.Reset() (+0.23 MB a run, the notes' measurement) grows the
#: process by 9.2 MB over them, 1.8 × the 5 MB limit, so the test still fails on it; 200 runs
#: (46 MB) tested the same thing five times over.
N_RUNS, WARM_UP = 40, 10


def _rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise RuntimeError("VmRSS not found")


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
def test_repeated_runs_do_not_grow_memory():
    params = load_parameter_set("larsson_drugge_table1")
    # short runs (the fewest spans allowed, 3 at 300 km/h, 2.2 s simulated): the leak is per
    # system, not per step
    run = RunConditions(speed_kmh=300.0, n_spans=3)
    for _ in range(WARM_UP):
        simulate(params, run)
    gc.collect()
    start = _rss_mb()
    for _ in range(N_RUNS):
        simulate(params, run)
    gc.collect()
    growth = _rss_mb() - start
    print(f"RSS growth over {N_RUNS} runs: {growth:.2f} MB (start {start:.1f} MB)")
    # 5 MB: the brief's limit; without SC.Reset() the notes measured +0.23 MB per run (46 MB)
    assert growth <= 5.0
