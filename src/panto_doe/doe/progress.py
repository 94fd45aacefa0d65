"""Progress of a batch on stderr: a bar with ETA (tqdm) on a terminal, plain lines when
stderr is redirected (a log file, ``nohup``), nothing in CI."""

from __future__ import annotations

import math
import os
import sys
import time
from types import TracebackType

from tqdm import tqdm

from panto_doe.doe.executors.child import Outcome

#: Environment variables that mark a CI run (set and not "0"/"false" → no bar).
CI_VARIABLES = ("CI", "PANTO_DOE_CI")


#: Plain progress lines: one each tenth of the runs, and at least one this often [s].
LINE_EVERY_S = 60.0


def _in_ci() -> bool:
    return any(
        os.environ.get(name, "").strip().lower() not in ("", "0", "false") for name in CI_VARIABLES
    )


def progress_wanted(requested: bool) -> bool:
    """Whether to draw a bar: requested, stderr is a terminal and this is not CI."""
    return requested and not _in_ci() and sys.stderr.isatty()


def progress_lines_wanted(requested: bool) -> bool:
    """Whether to print plain progress lines: requested, stderr is no terminal, not CI."""
    return requested and not _in_ci() and not sys.stderr.isatty()


def _duration(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.0f} min"


class BatchProgress:
    """Counts finished runs (and how many were not ok) for the runs actually executed."""

    def __init__(self, total: int, n_cached: int, enabled: bool, lines: bool = False) -> None:
        desc = f"runs ({n_cached} cached)" if n_cached else "runs"
        self._bar = tqdm(total=total, desc=desc, unit="run", disable=not enabled, file=sys.stderr)
        self._not_ok = 0
        self._lines = lines and not enabled
        self._total, self._done = total, 0
        self._step = max(1, math.ceil(total / 10))
        self._start = self._last_line = time.monotonic()

    def advance(self, outcome: Outcome) -> None:
        """Record one finished run."""
        if outcome.status != "ok":
            self._not_ok += 1
            self._bar.set_postfix(not_ok=self._not_ok, refresh=False)
        self._bar.update(1)
        self._done += 1
        if self._lines:
            self._line()

    def _line(self) -> None:
        """A plain line at each tenth of the runs, after :data:`LINE_EVERY_S`, and at the end."""
        now = time.monotonic()
        due = self._done % self._step == 0 or now - self._last_line >= LINE_EVERY_S
        if not (due or self._done == self._total):
            return
        self._last_line = now
        elapsed = now - self._start
        text = f"panto-doe: runs {self._done}/{self._total} done"
        if self._not_ok:
            text += f", {self._not_ok} not ok"
        text += f", {_duration(elapsed)} elapsed"
        if self._done < self._total:
            text += f", about {_duration(elapsed / self._done * (self._total - self._done))} left"
        print(text, file=sys.stderr, flush=True)

    def __enter__(self) -> BatchProgress:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._bar.close()
