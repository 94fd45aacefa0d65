"""A step coarser than the one verified for the band read gets a one-line warning; a verified
or default step gets none, and the summary states the band in words."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import run_cli

from panto_doe.model import time_steps as steps


def test_simulate_warns_in_one_line_for_a_step_coarser_than_verified(tmp_path: Path) -> None:
    verified = steps.verified_step_s("lumped", 0.0)
    coarse = min(2 * verified, 1e-3)
    assert coarse > verified  # the raw band's verified step leaves room for a coarser one
    args = ["simulate", "--speed", "200", "--spans", "3", "--eval-spans", "1", "2"]
    code, out, err = run_cli(
        [*args, "--lowpass-hz", "0", "--time-step", f"{coarse}", "--out", str(tmp_path / "a")]
    )
    assert code == 0
    lines = [line for line in err.splitlines() if line.startswith("warning:")]
    assert len(lines) == 1 and f"{verified:g} s verified" in lines[0] and "unfiltered" in lines[0]
    assert "unfiltered, step" in out
    code, out, err = run_cli(
        [*args, "--lowpass-hz", "0", "--time-step", f"{verified}", "--out", str(tmp_path / "b")]
    )
    assert code == 0 and "warning" not in err
    code, out, err = run_cli([*args, "--out", str(tmp_path / "c")])
    assert code == 0 and "warning" not in err and "contact force 0–20 Hz" in out


def test_simulate_prints_the_simulated_and_the_cpu_seconds(tmp_path: Path) -> None:
    """The cost line: the simulated span is the written time series' span."""
    args = ["simulate", "--speed", "200", "--spans", "3", "--eval-spans", "1", "2"]
    code, out, _ = run_cli([*args, "--out", str(tmp_path / "c")])
    assert code == 0
    match = re.search(r"([\d.]+) s simulated in ([\d.]+) CPU-s \(([\d.]+) CPU-s per", out)
    assert match, out
    time_s = np.loadtxt(tmp_path / "c" / "timeseries.csv", delimiter=",", skiprows=1, usecols=0)
    # 3 significant figures as printed
    assert float(match[1]) == pytest.approx(time_s[-1] - time_s[0], rel=5e-3)
    assert float(match[2]) > 0.0
    # the ratio printed to 2 significant figures (up to 5 % off), its parts to 3
    assert float(match[3]) == pytest.approx(float(match[2]) / float(match[1]), rel=0.06)
