"""A step coarser than the one verified for the band read gets a one-line warning; a verified
or default step gets none, and the summary states the band in words."""

from __future__ import annotations

from pathlib import Path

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
