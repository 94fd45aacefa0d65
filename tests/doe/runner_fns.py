"""Module-level functions for the runner tests, importable by worker processes.

``tests/doe/conftest.py`` puts this folder on ``sys.path``; worker processes get the test
process's ``sys.path`` (local backend) or ``PYTHONPATH`` (Dask workers started by the tests).
"""

from __future__ import annotations

import ctypes
import os
import time
import uuid
from pathlib import Path
from typing import Any

#: When set, every call of :func:`counted` leaves one file here (the invocation count).
COUNT_DIR_VARIABLE = "RUNNER_FNS_COUNT_DIR"


def polynomial(inputs: dict[str, Any]) -> dict[str, Any]:
    """A deterministic response surface with a nested response."""
    x, y = inputs["x"], inputs.get("nested", {}).get("y", 0.0)
    return {"f": 1.0 + 2.0 * x - 0.5 * y + 0.25 * x * y, "parts": {"x2": x * x, "y2": y * y}}


def counted(inputs: dict[str, Any]) -> dict[str, float]:
    """Record the invocation in $RUNNER_FNS_COUNT_DIR, sleep ``sleep_s``, return f(i)."""
    count_dir = os.environ.get(COUNT_DIR_VARIABLE)
    if count_dir:
        Path(count_dir, f"{inputs['i']}-{uuid.uuid4().hex}").touch()
    time.sleep(inputs["sleep_s"])
    return {"square": float(inputs["i"] ** 2), "root": inputs["i"] ** 0.5}


def misbehave(inputs: dict[str, Any]) -> dict[str, float]:
    """Behave as ``inputs["mode"]`` says: ok, raise, exit, exit_leaving_child, segfault, hang,
    bad_return."""
    mode = inputs["mode"]
    if mode == "raise":
        raise ValueError(f"deliberate failure for x={inputs['x']}")
    if mode == "exit":
        os._exit(3)
    if mode == "exit_leaving_child":  # the forked child keeps the worker's connection open
        if os.fork() == 0:
            time.sleep(60)
        os._exit(3)
    if mode == "segfault":
        ctypes.string_at(0)  # reads address 0: SIGSEGV in the worker process
    if mode == "hang":
        time.sleep(600)
    if mode == "bad_return":
        return {"text": "not a number"}  # type: ignore[dict-item]
    return {"double": 2.0 * inputs["x"]}


def flaky(inputs: dict[str, Any]) -> dict[str, float]:
    """Fail until called ``inputs["failures"] + 1`` times (attempts counted in ``dir``)."""
    marker_dir = Path(inputs["dir"])
    attempt = len(list(marker_dir.glob("attempt-*"))) + 1
    (marker_dir / f"attempt-{attempt}").touch()
    if attempt <= inputs["failures"]:
        raise RuntimeError(f"transient failure on attempt {attempt}")
    return {"attempt": float(attempt)}


def process_facts(inputs: dict[str, Any]) -> dict[str, float]:
    """The worker's pid, BLAS thread settings (as numbers) and the wall-clock interval of its
    ``sleep_s`` sleep; kills its process instead when ``inputs["exit"]`` is true."""
    if inputs.get("exit"):
        os._exit(3)
    start_s = time.time()
    time.sleep(inputs.get("sleep_s", 0.0))
    facts = {"pid": float(os.getpid()), "start_s": start_s, "end_s": time.time()}
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        facts[name] = float(os.environ.get(name, "-1"))
    return facts


def echo(inputs: dict[str, Any]) -> Any:
    """Return ``inputs["out"]`` as the responses (to test what the runner accepts)."""
    return inputs["out"]


def model_version() -> dict[str, str]:
    """A versions callable, as a user would pass one (e.g. a model's revision)."""
    return {"model": "test-model-7"}


def imported_before_the_run(inputs: dict[str, Any]) -> dict[str, float]:
    """1.0 when ``inputs["module"]`` was imported in this worker before fn's module was
    loaded (its load time is before this module's), else 0.0; and the worker's pid."""
    import sys

    module = sys.modules.get(inputs["module"])
    before = module is not None and getattr(module, "LOADED_AT", float("inf")) < LOADED_AT
    return {"preloaded": float(before), "pid": float(os.getpid())}


#: When this module was imported in the process (see :func:`imported_before_the_run`).
LOADED_AT = time.monotonic()
