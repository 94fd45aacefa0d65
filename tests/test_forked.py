"""map_forked: results in item order, exceptions raised again in the parent (an InputError
with its fields), a dying child reported, the same results with one worker or several."""

from __future__ import annotations

import os

import pytest

from panto_doe.errors import InputError
from panto_doe.forked import map_forked


def test_results_come_back_in_item_order_from_forked_children() -> None:
    parent = os.getpid()
    # a lambda and a closure over a local: the children are forks, nothing is pickled but
    # the results
    offset = 10
    results = map_forked(lambda item: (item + offset, os.getpid()), list(range(7)), 3)
    assert [value for value, _ in results] == [i + offset for i in range(7)]
    assert {pid for _, pid in results} - {parent}, "no item ran in a child"
    assert len({pid for _, pid in results}) == 3


def test_one_worker_runs_the_items_here_with_the_same_results() -> None:
    def square(item: int) -> tuple[int, int]:
        return item * item, os.getpid()

    here = map_forked(square, [1, 2, 3], 1)
    assert here == [(1, os.getpid()), (4, os.getpid()), (9, os.getpid())]
    assert [v for v, _ in map_forked(square, [1, 2, 3], 2)] == [v for v, _ in here]


def test_an_input_error_of_a_child_is_raised_with_its_fields() -> None:
    def check(item: int) -> int:
        if item == 2:
            raise InputError("too large", field="x", value=item, allowed="< 2")
        return item

    with pytest.raises(InputError) as caught:
        map_forked(check, [0, 1, 2, 3], 2)
    assert caught.value.field == "x" and caught.value.value == 2
    assert "too large" in str(caught.value)


def test_a_child_that_dies_is_reported_not_waited_for() -> None:
    def die(item: int) -> int:
        if item == 1:
            os._exit(3)
        return item

    with pytest.raises(RuntimeError, match="exit code 3"):
        map_forked(die, [0, 1, 2, 3], 2)


def test_ctrl_c_stops_the_parent_and_the_children_print_no_traceback(tmp_path) -> None:
    import signal
    import subprocess
    import sys
    import time

    script = tmp_path / "interrupted.py"
    script.write_text(
        "import pathlib, signal, sys, time\n"
        "from panto_doe.forked import map_forked\n"
        # as in a terminal: a background job of a non-interactive shell (CI) inherits
        # Ctrl-C ignored, and Python then installs no KeyboardInterrupt handler; a process
        # started from a thread or worker that blocks SIGINT inherits the block (the
        # disposition of a foreground job, as tests/doe/test_runner_resume.py's batch)
        "signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "def work(item):\n"
        "    pathlib.Path(sys.argv[1], str(item)).touch()\n"
        "    time.sleep(30)\n"
        "map_forked(work, [0, 1], 2)\n"
    )
    proc = subprocess.Popen(
        [sys.executable, str(script), str(tmp_path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a command started in a terminal
    )
    # both children at work (a fixed wait raced with the fork on a loaded machine)
    deadline = time.monotonic() + 60.0
    while not all((tmp_path / name).exists() for name in ("0", "1")):
        assert time.monotonic() < deadline and proc.poll() is None
        time.sleep(0.05)
    start = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C reaches the whole group, children too
    _, stderr = proc.communicate(timeout=20)
    assert time.monotonic() - start < 10.0  # the children did not run to their end
    assert proc.returncode != 0 and "KeyboardInterrupt" in stderr
    assert "Process ForkProcess" not in stderr  # no child's traceback
