"""No Exudyn import banner on any process, and ``simulate`` loads only what it needs.

Each test starts a fresh interpreter: the banner is printed once per process, at the first
import of Exudyn, and which modules a command loads shows only in a process of its own.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

RUN = {"speed_kmh": 220.0, "n_spans": 3, "eval_spans": [1, 2]}

#: Modules of the study-file machinery that ``simulate`` has no use for, and the libraries
#: it writes and evaluates a run without (each 0.35-0.5 s CPU to import, more than the
#: command's whole fixed-cost target of 0.5 s: benchmarks/bench_command.py).
NOT_FOR_SIMULATE = (
    "panto_doe.study.pipeline",
    "panto_doe.study.loading",
    "pydantic",
    "pandas",
    "scipy.optimize",
    "scipy.sparse",
    "matplotlib",
)

SIMULATE = f"""
import sys
from panto_doe.cli import console_main
sys.argv = ["panto-doe", "simulate", "--speed", "220", "--spans", "3", "--eval-spans", "1",
            "2", "--figure", "none", "-q", "--out", sys.argv[1]]
code = console_main()
print([name for name in {NOT_FOR_SIMULATE!r} if name in sys.modules])
sys.exit(code)
"""

STUDY_WORKER = f"""
from panto_doe.doe.runner import run_batch
from panto_doe.model import evaluate
table = run_batch(evaluate, [{{"run": {RUN!r}}}], backend="local", workers=1, progress=False)
assert (table["status"] == "ok").all(), table["error"].tolist()
"""


def _python(code: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=300
    )


def test_simulate_prints_no_banner_and_skips_the_study_machinery(tmp_path: Path) -> None:
    done = _python(SIMULATE, str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""
    assert done.stdout.splitlines() == ["[]"]  # -q: no other line; no study module loaded
    assert (tmp_path / "out" / "metrics.json").is_file()


def test_study_worker_processes_print_no_banner() -> None:
    done = _python(STUDY_WORKER)  # the worker inherits this interpreter's stdout and stderr
    assert done.returncode == 0, done.stderr
    assert "Imported exudyn" not in done.stdout + done.stderr
