"""Bad command-line inputs give exit 2 with file, field, value and what is allowed, before
any heavy work and without a traceback."""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from panto_doe.cli import EXIT_BAD_INPUT, main
from panto_doe.errors import InputError
from panto_doe.study import simulate_to_folder

TABLE = "T,y\n1,2\n-1,3\n1,4\n-1,5\n1,2\n"
TINY = Path(__file__).parent / "data" / "tiny_2x2.yaml"


def _run(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    assert "Traceback" not in err.getvalue()
    return code, err.getvalue()


def test_analyze_refuses_a_factor_named_twice(tmp_path: Path) -> None:
    table = tmp_path / "t.csv"
    table.write_text(TABLE)
    code, err = _run(["analyze", str(table), "--factors", "T,T", "--response", "y", "--out", "o"])
    assert code == EXIT_BAD_INPUT and "named twice" in err and "'T'" in err


def test_analyze_refuses_the_response_as_a_factor(tmp_path: Path) -> None:
    table = tmp_path / "t.csv"
    table.write_text(TABLE)
    code, err = _run(["analyze", str(table), "--factors", "T,y", "--response", "y", "--out", "o"])
    assert code == EXIT_BAD_INPUT and "also a factor" in err


def test_analyze_says_a_folder_is_a_folder(tmp_path: Path) -> None:
    code, err = _run(["analyze", str(tmp_path), "--factors", "T", "--response", "y", "--out", "o"])
    assert code == EXIT_BAD_INPUT and "is a folder, not a file" in err


#: Another user for the read-only cases when the tests run as root (root writes into a
#: folder of mode 0o555): ``setpriv`` (util-linux) runs the command as ``nobody``.
NOBODY_UID = 65534
SETPRIV = shutil.which("setpriv")


def _as_nobody(argv: list[str]) -> tuple[int, str]:
    """``panto-doe argv`` in a child process run as ``nobody`` (exit code, stderr)."""
    assert SETPRIV, "running as root without setpriv: the read-only case cannot be tested"
    ids = [f"--reuid={NOBODY_UID}", f"--regid={NOBODY_UID}", "--clear-groups"]
    code = "import sys; from panto_doe.cli import main; sys.exit(main(sys.argv[1:]))"
    done = subprocess.run(
        [SETPRIV, *ids, sys.executable, "-c", code, *argv],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert "Traceback" not in done.stderr, done.stderr
    return done.returncode, done.stderr


@pytest.fixture
def base(tmp_path: Path) -> Iterator[Path]:
    """The case's folder: ``tmp_path``, or as root a folder ``nobody`` may read (pytest's
    temporary folders are private to their user)."""
    if os.geteuid() != 0:
        yield tmp_path
        return
    with tempfile.TemporaryDirectory(prefix="panto-doe-ro-") as shared:
        os.chmod(shared, 0o755)
        yield Path(shared)


@pytest.mark.parametrize("command", ["simulate", "design", "analyze"])
@pytest.mark.parametrize("kind", ["file", "under_a_file", "read_only"])
def test_output_folders_that_cannot_be_written(base: Path, command: str, kind: str) -> None:
    """Exit 2 naming the folder, ``--out`` and what is allowed; a read-only folder is
    tested as a user it is read-only for (``nobody`` when the tests run as root)."""
    blocker = base / "blocker"
    blocker.write_text("x")
    out = {"file": blocker, "under_a_file": blocker / "sub", "read_only": base / "ro"}[kind]
    if kind == "read_only":
        out.mkdir()
        out.chmod(0o555)
    table = base / "t.csv"
    table.write_text(TABLE)
    argv = {
        "simulate": ["simulate", "--speed", "220", "--spans", "3"],
        "design": ["design", str(TINY)],
        "analyze": ["analyze", str(table), "--factors", "T", "--response", "y"],
    }[command]
    as_nobody = kind == "read_only" and os.geteuid() == 0
    code, err = (_as_nobody if as_nobody else _run)([*argv, "--out", str(out)])
    assert code == EXIT_BAD_INPUT, err
    assert str(out) in err and "--out" in err and "allowed:" in err
    assert ".tmp" not in err  # no temporary file name
    if kind == "read_only":
        assert list(out.iterdir()) == []  # nothing half-written


def test_simulate_names_an_unknown_figure_format(tmp_path: Path) -> None:
    code, err = _run(["simulate", "--speed", "220", "--figure", "gif", "--out", str(tmp_path)])
    assert code == EXIT_BAD_INPUT and "gif" in err and "png" in err and "none" in err
    with pytest.raises(InputError, match="figure") as raised:
        simulate_to_folder(tmp_path / "api", speed_kmh=220.0, figure="gif")
    assert raised.value.value == "gif" and "both" in str(raised.value.allowed)
    assert not (tmp_path / "api").exists()  # refused before the output folder is made
