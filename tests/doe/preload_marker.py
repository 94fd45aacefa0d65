"""A module a started worker imports ahead of its first run (tests/doe/test_started_workers.py)."""

import time

#: When this module was imported in the process.
LOADED_AT = time.monotonic()
