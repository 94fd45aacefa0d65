"""A results folder is written by one command at a time and belongs to one study.

The owner file (``panto-doe.owner.json``, held with flock) makes a second command exit 2 at
once or wait with ``--wait``; a dead owner's file is taken over; another study's folder is
refused unless ``--force``, which deletes only the files panto-doe writes; cached failures
end with the command that retries them.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK, EXIT_RUNS_FAILED, main
from panto_doe.io import parquet_available
from panto_doe.study.output_files import clear_study_files
from panto_doe.study.owner import OWNER_FILE, own_folder

TINY = (Path(__file__).parent / "data" / "tiny_2x2.yaml").read_text()
#: Holds a folder (argv[1]) in another process until killed; prints "held" once it does.
HOLDER = """
import sys, time
from pathlib import Path
from panto_doe.study.owner import own_folder
with own_folder(Path(sys.argv[1]), study="holder"):
    print("held", flush=True)
    time.sleep(600)
"""


@pytest.fixture
def study_file(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    return path


def _dead_pid() -> int:
    child = subprocess.Popen(["true"])
    child.wait()
    return child.pid


def test_a_held_folder_is_refused_at_once_naming_the_holder(study_file, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    with own_folder(out, study="first"):
        start_s = time.monotonic()
        code = main(["run", str(study_file), "--out", str(out), "-q"])
        seconds = time.monotonic() - start_s
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT
    assert seconds < 5.0  # validation only, no run (a shared machine: generous)
    assert "in use by another panto-doe command" in err
    assert f"pid {os.getpid()} on host {socket.gethostname()}" in err
    assert "--wait" in err
    assert not (out / "cache").exists()
    assert not (out / OWNER_FILE).exists()  # released by its holder


def test_wait_starts_when_the_holder_ends(study_file, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    held, release = threading.Event(), threading.Event()

    def hold() -> None:
        with own_folder(out, study="first"):
            held.set()
            release.wait(10.0)

    holder = threading.Thread(target=hold)
    holder.start()
    held.wait(10.0)
    threading.Timer(1.0, release.set).start()
    start_s = time.monotonic()
    code = main(["design", str(study_file), "--out", str(out), "--wait", "-q"])
    seconds = time.monotonic() - start_s
    holder.join()
    assert code == EXIT_OK
    assert seconds >= 0.9
    assert "waiting for" in capsys.readouterr().err
    assert (out / "design.csv").is_file()


def test_the_owner_file_of_a_killed_command_is_taken_over(study_file, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLDER, str(out)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        assert main(["design", str(study_file), "--out", str(out), "-q"]) == EXIT_BAD_INPUT
        assert f"pid {holder.pid} on host" in capsys.readouterr().err
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    finally:
        holder.kill()
        holder.wait()
    assert json.loads((out / OWNER_FILE).read_text())["pid"] == holder.pid  # left behind
    assert main(["design", str(study_file), "--out", str(out), "-q"]) == EXIT_OK
    err = capsys.readouterr().err
    assert f"taking over {out}: its previous owner (pid {holder.pid} on host" in err
    assert "is no longer running" in err
    assert not (out / OWNER_FILE).exists()


def test_a_dead_pid_of_this_host_is_taken_over_another_host_is_not(study_file, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    record = {"pid": _dead_pid(), "host": socket.gethostname(), "study": "old"}
    (out / OWNER_FILE).write_text(json.dumps(record))
    assert main(["design", str(study_file), "--out", str(out), "-q"]) == EXIT_OK
    assert f"(pid {record['pid']} on host" in capsys.readouterr().err

    (out / OWNER_FILE).write_text(json.dumps(dict(record, host="elsewhere.example")))
    assert main(["design", str(study_file), "--out", str(out), "-q"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "another host" in err and "elsewhere.example" in err
    assert f"delete {out / OWNER_FILE}" in err
    assert (out / OWNER_FILE).is_file()  # not ours to delete


def test_another_study_is_refused_and_force_deletes_only_its_files(study_file, tmp_path, capsys):
    out = tmp_path / "out"
    study_file.write_text(TINY + "keep_timeseries: [worst]\n")  # timeseries/ is listed too
    # serial: no worker processes to start (timeout_s is not enforced there)
    argv = ["run", str(study_file), "--out", str(out), "--backend", "serial", "-q"]
    with pytest.warns(UserWarning, match="serial"):
        assert main(argv) == EXIT_OK
    (out / "table3_comparison.csv").write_text("as the Table 3 study leaves it\n")
    (out / "notes.txt").write_text("mine")
    (out / "figures").mkdir(exist_ok=True)
    (out / "figures" / "sketch.png").write_bytes(b"mine")
    assert (out / "analysis" / "total.std_N" / "effects.csv").is_file()
    assert (out / "timeseries" / "index.json").is_file()
    # Every file a run wrote is one clear_study_files knows (on a copy of the folder).
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    cleared = clear_study_files(copy)
    assert sorted(str(p.relative_to(copy)) for p in cleared.kept) == [
        "figures/sketch.png",
        "notes.txt",
    ]
    assert sorted(str(p.relative_to(copy)) for p in copy.rglob("*")) == [
        "figures",
        "figures/sketch.png",
        "notes.txt",
    ]

    other = tmp_path / "other.yaml"  # another study: one response, another name
    other.write_text(TINY.replace("name: tiny", "name: other"))
    argv = ["run", str(other), "--out", str(out), "--backend", "serial", "-q"]
    assert main(argv) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "holds the results of another study ('tiny'" in err and "--force" in err
    assert (out / "table3_comparison.csv").is_file()  # untouched

    # design --force clears as run --force does (and leaves only the design to look at)
    assert main(["design", str(other), "--out", str(out), "--force", "-q"]) == EXIT_OK
    err = capsys.readouterr().err
    assert "--force: deleted" in err and "of study 'tiny'" in err
    assert "kept 2 that panto-doe did not write: figures/sketch.png, notes.txt" in err
    parquet = ["design.parquet", "design_coded.parquet"] if parquet_available() else []
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*")) == sorted(
        [
            "design.csv",
            "design_coded.csv",
            *parquet,
            "figures",
            "figures/sketch.png",
            "notes.txt",
            "study.lock.yaml",
        ]
    )
    assert (out / "notes.txt").read_text() == "mine"
    assert "name: other" in (out / "study.lock.yaml").read_text()


def test_cached_failures_end_with_the_command_that_retries_them(study_file, tmp_path, capsys):
    study_file.write_text(TINY.replace("timeout_s: 120", "timeout_s: 0.05"))  # runs ≈ 0.3 s
    out = tmp_path / "out"
    argv = ["run", str(study_file), "--out", str(out), "-q"]
    assert main(argv) == EXIT_RUNS_FAILED
    err = capsys.readouterr().err
    assert "4 run(s) failed or timed out" in err
    assert "reported from the cache" not in err  # they did run
    assert f"{' '.join(argv[:4])} --retry-failed" in err

    study_file.write_text(TINY)  # timeout raised: the cached timeouts are still reported
    assert main(argv) == EXIT_RUNS_FAILED
    err = capsys.readouterr().err
    assert "4 of them reported from the cache of an earlier run, not run again" in err
    assert "raising execution.timeout_s" in err and "--retry-failed" in err

    assert main([*argv, "--retry-failed"]) == EXIT_OK
