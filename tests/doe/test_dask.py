"""Dask backend against a real ``dask scheduler`` + ``dask worker`` on 127.0.0.1."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import analytic_functions
import pytest
import runner_fns
from pandas.testing import assert_frame_equal

from panto_doe.doe.analysis import sobol_indices
from panto_doe.doe.designs.sobol_design import sobol_sample
from panto_doe.doe.factors import Factor
from panto_doe.doe.runner import run_batch

pytest.importorskip("distributed")

pytestmark = pytest.mark.slow

DASK = str(Path(sys.executable).with_name("dask"))
FNS_DIR = str(Path(runner_fns.__file__).parent)
EXECUTION_COLUMNS = ["wall_time_s", "host"]
MODES = ["ok", "raise", "exit", "ok", "segfault", "hang", "bad_return", "ok", "ok"]
MISBEHAVING_RUNS = [{"mode": mode, "x": float(i)} for i, mode in enumerate(MODES)]


@pytest.fixture(scope="module")
def scheduler_address(tmp_path_factory) -> Iterator[str]:
    """Address of a scheduler (random free port) with 2 single-thread workers."""
    from distributed import Client

    folder = tmp_path_factory.mktemp("dask")
    scheduler_file = folder / "scheduler.json"
    env = {**os.environ, "PYTHONPATH": FNS_DIR}
    logs = [open(folder / f"{name}.log", "wb") for name in ("scheduler", "worker")]
    scheduler = subprocess.Popen(
        [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
         "--scheduler-file", str(scheduler_file)],
        stdout=logs[0], stderr=subprocess.STDOUT, env=env,
    )  # fmt: skip
    processes = [scheduler]
    try:
        deadline_s = time.monotonic() + 60.0
        while not scheduler_file.exists():
            assert scheduler.poll() is None, (folder / "scheduler.log").read_text()
            assert time.monotonic() < deadline_s, "scheduler did not start"
            time.sleep(0.1)
        address = json.loads(scheduler_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        worker_command = [DASK, "worker", address, "--nworkers", "2", "--nthreads", "1",
                          "--no-dashboard", "--host", "127.0.0.1"]  # fmt: skip
        processes.append(
            subprocess.Popen(worker_command, stdout=logs[1], stderr=subprocess.STDOUT, env=env)
        )
        with Client(address) as client:
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in reversed(processes):
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        for log in logs:
            log.close()


def test_dask_table_equals_local_table(scheduler_address):
    options = {"workers": 2, "timeout_s": 1.0, "progress": False}
    local = run_batch(runner_fns.misbehave, MISBEHAVING_RUNS, **options)
    dask = run_batch(
        runner_fns.misbehave, MISBEHAVING_RUNS, backend="dask", scheduler=scheduler_address,
        **options,
    )  # fmt: skip
    assert list(dask.status) == [
        "ok", "failed", "failed", "ok", "failed", "timeout", "failed", "ok", "ok"
    ]  # fmt: skip
    assert_frame_equal(dask.drop(columns=EXECUTION_COLUMNS), local.drop(columns=EXECUTION_COLUMNS))


@pytest.mark.parametrize(("retries", "status", "attempts"), [(0, "failed", 1), (1, "ok", 2)])
def test_dask_retries_failed_runs(scheduler_address, tmp_path, retries, status, attempts):
    runs = [{"dir": str(tmp_path), "failures": 1}]
    table = run_batch(runner_fns.flaky, runs, backend="dask", scheduler=scheduler_address,
                      retries=retries, progress=False)  # fmt: skip
    assert table.status[0] == status
    assert len(list(tmp_path.glob("attempt-*"))) == attempts


def test_dask_results_are_cached_for_any_backend(scheduler_address, tmp_path, monkeypatch):
    runs = [{"i": i, "sleep_s": 0.0} for i in range(6)]
    cache_dir = tmp_path / "cache"
    dask = run_batch(runner_fns.counted, runs, backend="dask", scheduler=scheduler_address,
                     cache_dir=cache_dir, progress=False)  # fmt: skip
    count_dir = tmp_path / "count"
    count_dir.mkdir()
    monkeypatch.setenv(runner_fns.COUNT_DIR_VARIABLE, str(count_dir))
    local = run_batch(runner_fns.counted, runs, cache_dir=cache_dir, progress=False)
    assert list(count_dir.iterdir()) == []
    assert_frame_equal(local, dask)


def test_dask_without_scheduler_starts_a_local_cluster():
    runs = [{"x": float(x), "nested": {"y": 1.0}} for x in range(6)]
    serial = run_batch(runner_fns.polynomial, runs, backend="serial", progress=False)
    dask = run_batch(runner_fns.polynomial, runs, backend="dask", workers=2, progress=False)
    assert_frame_equal(dask.drop(columns=EXECUTION_COLUMNS), serial.drop(columns=EXECUTION_COLUMNS))


def test_a_sobol_sample_through_dask_gives_the_serial_indices(scheduler_address):
    factors = [Factor(f"x{i}", low=-math.pi, high=math.pi) for i in (1, 2, 3)]
    design = sobol_sample(factors, 8, seed=1)  # 40 runs of the Ishigami function
    ordered = design.in_run_order()
    runs, ids = ordered[design.factor_names].to_dict("records"), list(ordered["std_order"])
    indices = []
    for backend in ("serial", "dask"):
        batch = run_batch(analytic_functions.ishigami, runs, run_ids=ids, backend=backend,
                          scheduler=scheduler_address if backend == "dask" else None,
                          progress=False)  # fmt: skip
        data = design.natural.merge(batch[["run_id", "y"]], left_on="std_order", right_on="run_id")
        indices.append(sobol_indices(data, "y", design.info, seed=1)["sensitivity"])
    assert_frame_equal(indices[0], indices[1])
