"""``panto-doe design STUDY`` prints the design (first rows, run count) and, for a two-level
fraction, the resolution and the alias structure to 3-factor words."""

from __future__ import annotations

from pathlib import Path

import pytest

from panto_doe.cli import EXIT_OK, main
from panto_doe.doe import designs
from panto_doe.doe.factors import Factor
from panto_doe.study.design_text import alias_lines

TINY = Path(__file__).parent / "data" / "tiny_2x2.yaml"


def test_the_2_8_4_screen(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", "screening_fractional", "--out", str(tmp_path / "r")]) == EXIT_OK
    out = capsys.readouterr().out
    assert "design fractional_factorial, 16 run(s), 8 factor(s)" in out
    assert "… 8 more run(s) in design.csv" in out
    assert "resolution IV" in out
    assert "alias structure (up to 3-factor words):" in out
    # the seven two-factor chains of the 2^(8−4)_IV, each with its three aliases
    chains = [line.strip() for line in out.splitlines() if line.startswith("  ")]
    two_factor = [c for c in chains if c.split(" = ")[0].count(":") == 1]
    assert len(two_factor) == 7
    assert "C:K = F:m_c = S:C_c = C_F:P" in two_factor
    # main effects: aliased with 3-factor words only (resolution IV); no 4-factor word shown
    main_chains = [c for c in chains if ":" not in c.split(" = ")[0]]
    assert len(main_chains) == 8
    assert all(term.count(":") == 2 for c in main_chains for term in c.split(" = ")[1:])
    assert (tmp_path / "r" / "design.csv").is_file()


def test_a_full_factorial_says_no_aliasing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["design", str(TINY), "--out", str(tmp_path / "r")]) == EXIT_OK
    out = capsys.readouterr().out
    assert "design full_factorial_2level, 4 run(s), 2 factor(s)" in out
    assert "no aliasing" in out and "more run(s)" not in out


def test_quiet_prints_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["-q", "design", str(TINY), "--out", str(tmp_path / "r")]) == EXIT_OK
    assert capsys.readouterr().out == ""


def test_non_regular_plackett_burman() -> None:
    d = designs.plackett_burman([Factor(f"X{i}", 0, 1) for i in range(9)], seed=1)
    (line,) = alias_lines(d.coded, d.factor_names)
    assert "non-regular" in line and "partially aliased" in line
