"""Workers started ahead of a batch (``start_workers``): they import the preload modules as
they start, the batch runs on them, those it does not take are killed, and a preload module
that cannot be imported does not stop the worker."""

from __future__ import annotations

import os
import time

import runner_fns

from panto_doe.doe.runner import run_batch, start_workers


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_started_workers_import_the_preload_before_the_first_run_and_run_the_batch():
    with start_workers(2, ["preload_marker"]) as started:
        pids = {sandbox._proc.pid for sandbox in started._idle}
        runs = [{"module": "preload_marker", "i": i} for i in range(4)]
        table = run_batch(runner_fns.imported_before_the_run, runs, workers=2, started=started)
    assert table["status"].eq("ok").all()
    assert table["preloaded"].eq(1.0).all()
    assert set(table["pid"].astype(int)) == pids  # the runs ran on the started workers


def test_workers_no_batch_takes_are_killed():
    with start_workers(3, ["preload_marker"]) as started:
        pids = [sandbox._proc.pid for sandbox in started._idle]
        table = run_batch(runner_fns.polynomial, [{"x": 1.0}], workers=1, started=started)
        assert table["status"].eq("ok").all()
        assert started._idle == []
    deadline = time.monotonic() + 10.0
    while any(_alive(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(_alive(pid) for pid in pids)


def test_a_preload_that_cannot_be_imported_does_not_stop_the_worker():
    # fn's own import errors are reported when fn is loaded (test_runner.py); a preload is
    # only a head start
    with start_workers(1, ["no_such_module_anywhere"]) as started:
        table = run_batch(runner_fns.polynomial, [{"x": 2.0}], workers=1, started=started)
    assert table.loc[0, "status"] == "ok"
    assert table.loc[0, "f"] == 5.0
