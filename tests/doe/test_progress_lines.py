"""Plain progress lines when stderr is redirected (a log, nohup): a long batch says how far
it is at each tenth of the runs instead of nothing until it ends; none under CI."""

from __future__ import annotations

import sys
from types import SimpleNamespace

import pytest

from panto_doe.doe.progress import BatchProgress, progress_lines_wanted


@pytest.fixture
def redirected(monkeypatch):
    for name in ("CI", "PANTO_DOE_CI"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)


def test_lines_only_off_a_terminal_and_outside_ci(monkeypatch, redirected):
    assert progress_lines_wanted(True) and not progress_lines_wanted(False)
    monkeypatch.setenv("CI", "true")
    assert not progress_lines_wanted(True)
    monkeypatch.delenv("CI")
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert not progress_lines_wanted(True)  # a terminal gets the bar instead


def test_a_line_each_tenth_and_at_the_end(redirected, capsys):
    with BatchProgress(20, 0, enabled=False, lines=True) as progress:
        for k in range(20):
            progress.advance(SimpleNamespace(status="failed" if k == 3 else "ok"))
    lines = capsys.readouterr().err.splitlines()
    assert [line.split()[2] for line in lines] == [f"{k}/20" for k in range(2, 21, 2)]
    assert "1 not ok" in lines[1] and "1 not ok" not in lines[0]
    assert "left" in lines[0] and "left" not in lines[-1]
    assert lines[-1].startswith("panto-doe: runs 20/20 done")


def test_no_lines_when_not_asked(redirected, capsys):
    with BatchProgress(5, 0, enabled=False, lines=False) as progress:
        for _ in range(5):
            progress.advance(SimpleNamespace(status="ok"))
    assert capsys.readouterr().err == ""
