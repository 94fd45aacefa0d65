"""kill -9 of a running batch, then resume: nothing lost, nothing run twice, same results.
Ctrl-C of a running batch: it ends at once, with its worker processes, and retries nothing."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import runner_fns
from pandas.testing import assert_frame_equal

from panto_doe.doe.cache import cache_key
from panto_doe.doe.runner import run_batch

FNS_DIR = str(Path(runner_fns.__file__).parent)
N_RUNS = 16
RUNS = [{"i": i, "sleep_s": 0.15} for i in range(N_RUNS)]

# The batch starts with the Ctrl-C disposition of a foreground job (SIGINT unblocked, Python's
# handler), whatever the pytest process passed on: a process started with SIGINT ignored
# keeps ignoring it (Python installs its handler only over SIG_DFL), and a non-interactive
# shell starts every `cmd &` so — `.ci/run > log &` made the Ctrl-C test time out.
# ``--attempts DIR`` leaves a marker per attempt of a run (Sandbox.call), retries included.
BATCH_SCRIPT = f"""
import signal
signal.pthread_sigmask(signal.SIG_UNBLOCK, {{signal.SIGINT}})
signal.signal(signal.SIGINT, signal.default_int_handler)
import pathlib, runner_fns, sys, uuid
from panto_doe.doe.executors.sandbox import Sandbox
from panto_doe.doe.runner import run_batch
def counted_call(self, job, inputs, call=Sandbox.call):
    pathlib.Path(sys.argv[4], f"{{inputs['i']}}-{{uuid.uuid4().hex}}").touch()
    return call(self, job, inputs)
if __name__ == "__main__":
    if sys.argv[4]:
        Sandbox.call = counted_call
    runs = [{{"i": i, "sleep_s": float(sys.argv[2])}} for i in range({N_RUNS})]
    run_batch(
        runner_fns.counted, runs, workers=2, retries=int(sys.argv[3]), cache_dir=sys.argv[1],
        progress=False,
    )
"""


def start_batch(
    cache_dir: Path, count_dir: Path, sleep_s: float, retries: int = 0, attempts_dir: str = ""
) -> subprocess.Popen[bytes]:
    """BATCH_SCRIPT in a subprocess whose fn calls leave markers in ``count_dir``."""
    env = dict(os.environ, PYTHONPATH=FNS_DIR, **{runner_fns.COUNT_DIR_VARIABLE: str(count_dir)})
    command = [
        sys.executable, "-c", BATCH_SCRIPT, str(cache_dir), str(sleep_s), str(retries),
        attempts_dir,
    ]  # fmt: skip
    return subprocess.Popen(command, env=env, stderr=subprocess.PIPE)


def wait_until_gone(count_dir: Path) -> list[int]:
    """Wait up to 5 s (a loaded machine) for the workers of a batch to exit; the survivors."""
    deadline_s = time.monotonic() + 5.0
    while workers_of(count_dir) and time.monotonic() < deadline_s:
        time.sleep(0.05)
    return workers_of(count_dir)


def workers_of(count_dir: Path) -> list[int]:
    """Pids of live worker processes whose environment names ``count_dir`` (Linux /proc)."""
    pids = []
    for proc in Path("/proc").iterdir():
        try:
            if (
                b"child.py" in (proc / "cmdline").read_bytes()
                and str(count_dir).encode() in (proc / "environ").read_bytes()
            ):
                pids.append(int(proc.name))
        except OSError:  # not a process, gone, or not ours
            continue
    return pids


def invocations(count_dir: Path) -> list[int]:
    """Indices of the runs fn was called for, one entry per call (sorted)."""
    return sorted(int(marker.name.split("-")[0]) for marker in count_dir.iterdir())


@pytest.mark.slow
def test_resume_after_kill_9_runs_exactly_the_missing_runs(tmp_path, monkeypatch):
    cache_dir, killed_dir, resumed_dir = tmp_path / "cache", tmp_path / "c1", tmp_path / "c2"
    killed_dir.mkdir()
    resumed_dir.mkdir()
    batch = start_batch(cache_dir, killed_dir, 0.15)
    try:
        deadline_s = time.monotonic() + 60.0
        while len(list(cache_dir.glob("*.json"))) < 5:
            assert batch.poll() is None, "batch ended before it could be killed"
            assert time.monotonic() < deadline_s, "batch made no progress"
            time.sleep(0.01)
        assert len(workers_of(killed_dir)) == 2  # the orphan check below can see them
        os.kill(batch.pid, signal.SIGKILL)
    finally:
        batch.kill()
        batch.wait()
    # The killed batch's worker processes notice they are orphaned and exit (they poll every
    # 0.2 s).
    assert wait_until_gone(killed_dir) == []
    keys = [cache_key(point) for point in RUNS]
    cached_at_kill = {i for i, key in enumerate(keys) if (cache_dir / f"{key}.json").exists()}
    assert 5 <= len(cached_at_kill) < N_RUNS, "the kill did not land mid-batch"
    assert set(invocations(killed_dir)) >= cached_at_kill

    monkeypatch.setenv(runner_fns.COUNT_DIR_VARIABLE, str(resumed_dir))
    resumed = run_batch(runner_fns.counted, RUNS, workers=2, cache_dir=cache_dir, progress=False)
    # Every run not cached at the kill ran exactly once more; no cached run ran again.
    assert invocations(resumed_dir) == sorted(set(range(N_RUNS)) - cached_at_kill)
    assert len(list(cache_dir.glob("*.json"))) == N_RUNS

    monkeypatch.delenv(runner_fns.COUNT_DIR_VARIABLE)
    uninterrupted = run_batch(runner_fns.counted, RUNS, workers=2, progress=False)
    columns = ["run_id", "i", "sleep_s", "square", "root", "status", "error", "versions"]
    assert_frame_equal(resumed[columns], uninterrupted[columns])
    assert list(resumed.status) == ["ok"] * N_RUNS


def interrupt_running_batch(tmp_path: Path, *, retries: int = 0, to_thread: bool = False):
    """Start a batch of 30 s runs, send SIGINT once both workers are in fn, return
    (stderr, seconds to exit, count_dir, attempts_dir).

    ``to_thread``: the signal goes to a thread other than the main one (kill(2) of a thread
    id delivers it to that thread, as the kernel may do with any process-directed signal).
    """
    count_dir, attempts_dir = tmp_path / "count", tmp_path / "attempts"
    count_dir.mkdir()
    attempts_dir.mkdir()
    batch = start_batch(tmp_path / "cache", count_dir, 30.0, retries, str(attempts_dir))
    try:
        deadline_s = time.monotonic() + 60.0
        while len(workers_of(count_dir)) < 2 or len(list(count_dir.iterdir())) < 2:
            assert batch.poll() is None, batch.stderr.read().decode()
            assert time.monotonic() < deadline_s, "workers did not start"
            time.sleep(0.01)
        target = batch.pid
        if to_thread:
            target = max(int(task.name) for task in Path(f"/proc/{batch.pid}/task").iterdir())
            assert target != batch.pid
        start_s = time.monotonic()
        os.kill(target, signal.SIGINT)
        _, stderr = batch.communicate(timeout=10.0)
        return stderr, time.monotonic() - start_s, count_dir, attempts_dir
    finally:
        batch.kill()
        batch.wait()


@pytest.mark.slow
def test_ctrl_c_stops_the_batch_and_its_worker_processes(tmp_path):
    stderr, _, count_dir, _ = interrupt_running_batch(tmp_path)
    assert b"KeyboardInterrupt" in stderr
    assert wait_until_gone(count_dir) == []
    assert not (tmp_path / "cache").exists()  # nothing finished, nothing cached


def test_ctrl_c_does_not_retry_the_runs_it_killed(tmp_path):
    # Each killed run is a failed outcome; with retries left, the supervisor used to start it
    # again in a new worker process while the batch was stopping.
    stderr, _, count_dir, attempts_dir = interrupt_running_batch(tmp_path, retries=3)
    assert b"KeyboardInterrupt" in stderr
    assert sorted(invocations(attempts_dir)) == [0, 1]  # the two running runs, once each
    assert invocations(count_dir) == [0, 1]
    assert wait_until_gone(count_dir) == []


def test_ctrl_c_delivered_to_another_thread_stops_the_batch(tmp_path):
    # The signal handler runs in the main thread only, which used to wait on the results
    # without a timeout: the Ctrl-C took effect when a run finished (here after 30 s).
    stderr, seconds, count_dir, _ = interrupt_running_batch(tmp_path, to_thread=True)
    assert b"KeyboardInterrupt" in stderr
    assert seconds < 10.0
    assert wait_until_gone(count_dir) == []
