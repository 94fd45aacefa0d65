"""Helpers shared by the CLI tests."""

from __future__ import annotations

import contextlib
import io

from panto_doe.cli import main


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    """``panto-doe argv``: (exit code, stdout, stderr); never a traceback."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(argv)
    assert "Traceback" not in err.getvalue()
    return code, out.getvalue(), err.getvalue()
