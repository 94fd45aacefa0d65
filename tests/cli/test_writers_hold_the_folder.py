"""Every command that writes a folder holds it (``panto-doe.owner.json``): while another
command holds it, ``simulate``, ``analyze``, ``en50318``, ``compare`` and ``discrepancy`` are
refused at once (exit 2, nothing written), and ``design`` before it prints the design."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_helpers import run_cli

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK
from panto_doe.study.owner import OWNER_FILE, own_folder

ARGS = {
    "simulate": ["--speed", "200"],
    "analyze": ["table.csv", "--factors", "A", "--response", "y"],
    "en50318": [],
    "compare": ["results/a", "results/b"],
    "discrepancy": ["free_decay_friction"],
}


@pytest.mark.parametrize("command", sorted(ARGS))
def test_a_held_folder_refuses_the_command_before_any_work(tmp_path: Path, command: str):
    out = tmp_path / "busy"
    out.mkdir()
    table = tmp_path / "table.csv"  # analyze checks its table first: give it one
    table.write_text("A,y\n-1,1.0\n1,2.0\n", encoding="utf-8")
    args = [str(table) if a == "table.csv" else a for a in ARGS[command]]
    with own_folder(out, study="larsson_drugge_table3"):
        code, stdout, err = run_cli([command, *args, "--out", str(out)])
    assert code == EXIT_BAD_INPUT
    assert "in use by another panto-doe command" in err and "larsson_drugge_table3" in err
    assert stdout == ""
    assert sorted(p.name for p in out.iterdir()) == []  # nothing written, owner file gone


def test_the_owner_file_is_gone_after_a_command(tmp_path: Path):
    out = tmp_path / "list_out"
    code, _, err = run_cli(
        ["analyze", "missing.csv", "--factors", "A", "--response", "y", "--out", str(out)]
    )
    assert code == EXIT_BAD_INPUT and "missing.csv" in err
    assert not (out / OWNER_FILE).exists()


def test_design_refuses_a_held_folder_before_printing_the_design(tmp_path: Path):
    out = tmp_path / "busy"
    out.mkdir()
    with own_folder(out, study="other"):
        code, stdout, err = run_cli(["design", "quick_check", "--out", str(out)])
    assert code == EXIT_BAD_INPUT and "in use" in err
    assert stdout == ""  # the design is not printed and then refused
    code, stdout, err = run_cli(["design", "quick_check", "--out", str(out)])
    assert code == EXIT_OK, err
    assert "full_factorial_2level" in stdout or "runs" in stdout
    assert (out / "design.csv").is_file()
