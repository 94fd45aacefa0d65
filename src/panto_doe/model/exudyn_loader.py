"""The one way the model imports Exudyn: its fast build, its import banner silenced.

Called by the functions that build or solve a system, so importing :mod:`panto_doe.model`
(e.g. to load a parameter set or check a study) neither loads Exudyn nor sets anything.

The fast build prints ``Imported exudyn fast version without range checks`` on every
import, i.e. once in every process that runs the model (the ``simulate`` command and each
worker process of a study). That line is dropped; anything else Exudyn prints while it is
imported (e.g. that the fast build was asked for but not loaded, and why) goes to stderr.
"""

from __future__ import annotations

import contextlib
import io
import sys
from functools import cache
from types import ModuleType

#: The line Exudyn's fast build prints on import (nothing to act on: it is what we asked for).
FAST_BANNER = "Imported exudyn fast version without range checks"


@cache
def load_exudyn() -> ModuleType:
    """Import and return ``exudyn`` (``sys.exudynFast`` first: the faster build, measured)."""
    sys.exudynFast = True  # must precede the first `import exudyn` of the process
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):  # Exudyn prints with Python's print()
        import exudyn
    notes = [line for line in printed.getvalue().splitlines() if line.strip() != FAST_BANNER]
    if notes:
        print("\n".join(notes), file=sys.stderr)
    return exudyn
