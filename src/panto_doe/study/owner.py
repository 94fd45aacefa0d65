"""The owner file of a results folder: one ``panto-doe`` command writes a folder at a time.

Not to be confused with ``study.lock.yaml`` (:mod:`panto_doe.study.lock`), the frozen
description of the study whose results the folder holds. The owner file,
``panto-doe.owner.json``, exists while a ``panto-doe run`` or ``design`` writes the folder and
names the process doing so (pid, host, study, command, start time).

Ownership is an exclusive ``flock`` on that file, held until the command ends: the kernel
releases it when the process dies in any way (``kill -9`` included), so a lock held is a
process alive. The JSON text only says who it is:

- held by a live process → a second command exits at once with an InputError naming the
  holder (exit code 2), or with ``wait=True`` polls until the folder is free;
- left behind by a dead process of this host (nobody holds the lock) → taken over, with a
  message naming the dead owner;
- left behind by a process of another host (a shared filesystem) → refused: this machine
  cannot tell whether it still runs; the message says which file to delete if it does not.

POSIX only (``fcntl``), like the local runner.
"""

from __future__ import annotations

import contextlib
import datetime
import fcntl
import json
import os
import socket
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from panto_doe.errors import InputError
from panto_doe.io import output_folder

OWNER_FILE = "panto-doe.owner.json"
#: How often a waiting command checks whether the folder became free.
WAIT_POLL_S = 0.5


def _stderr(text: str) -> None:
    print(f"panto-doe: {text}", file=sys.stderr, flush=True)


def describe(owner: dict[str, Any] | None) -> str:
    """'pid 123 on host h, study s, since 2026-…' for an owner record (or what is known)."""
    if not owner:
        return "an unknown process (its owner file is empty or being written)"
    return (
        f"pid {owner.get('pid', '?')} on host {owner.get('host', '?')}, "
        f"study {owner.get('study', '?')!r}, since {owner.get('started', '?')}"
    )


def _parse(text: str) -> dict[str, Any] | None:
    try:
        record = json.loads(text)
    except ValueError:
        return None
    return record if isinstance(record, dict) else None


def _read(path: Path) -> dict[str, Any] | None:
    """The owner record at ``path``; retried briefly while its holder is writing it."""
    for _ in range(5):
        try:
            record = _parse(path.read_text(encoding="utf-8"))
        except OSError:
            return None
        if record is not None:
            return record
        time.sleep(0.05)
    return None


def _read_fd(fd: int) -> str:
    chunks = []
    offset = 0
    while chunk := os.pread(fd, 65536, offset):
        chunks.append(chunk)
        offset += len(chunk)
    return b"".join(chunks).decode("utf-8", errors="replace")


def _is_current(fd: int, path: Path) -> bool:
    """Whether the file locked through ``fd`` is still the one at ``path`` (a releasing
    owner deletes it; whoever waited on the deleted file must start again)."""
    try:
        here, there = os.fstat(fd), os.stat(path)
    except FileNotFoundError:
        return False
    return (here.st_dev, here.st_ino) == (there.st_dev, there.st_ino)


def _busy(folder: Path, path: Path, owner: dict[str, Any] | None) -> InputError:
    return InputError(
        f"the results folder is in use by another panto-doe command ({describe(owner)}); "
        f"wait for it to end, or add --wait to start when it has (owner file {path})",
        file=str(folder),
        allowed="a folder no other panto-doe run or design is writing",
    )


@contextlib.contextmanager
def own_folder(
    folder: Path,
    *,
    study: str,
    wait: bool = False,
    say: Callable[[str], None] = _stderr,
) -> Iterator[dict[str, Any]]:
    """Hold ``folder`` (which must exist) for the duration of the block.

    Yields this process's owner record. ``say`` receives the take-over and waiting messages.

    Raises
    ------
    InputError
        The folder is held by a live process (unless ``wait``), or its owner file names a
        process of another host.
    """
    path = folder / OWNER_FILE
    waiting_said = False
    while True:
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        except OSError as error:
            raise InputError(
                f"cannot create the owner file: {error.strerror}",
                file=str(path),
                allowed="a writable results folder",
            ) from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            holder = _read(path)
            if not wait:
                raise _busy(folder, path, holder) from None
            if not waiting_said:
                say(f"waiting for {folder} to be free (held by {describe(holder)})")
                waiting_said = True
            time.sleep(WAIT_POLL_S)
            continue
        if not _is_current(fd, path):
            os.close(fd)
            continue
        break
    ours = False
    try:
        previous_text = _read_fd(fd)
        previous = _parse(previous_text)
        host = socket.gethostname()
        if previous_text.strip():
            if previous is not None and previous.get("host") != host:
                raise InputError(
                    f"the results folder's owner file names a process of another host "
                    f"({describe(previous)}), which this machine cannot check; if that "
                    f"command no longer runs, delete {path}",
                    file=str(folder),
                    allowed="a folder no other panto-doe run or design is writing",
                )
            left = describe(previous) if previous is not None else "unreadable"
            say(f"taking over {folder}: its previous owner ({left}) is no longer running")
        record = {
            "pid": os.getpid(),
            "host": host,
            "study": study,
            "command": " ".join(sys.argv),
            "started": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        }
        data = (json.dumps(record, indent=1) + "\n").encode("utf-8")
        os.ftruncate(fd, 0)
        os.pwrite(fd, data, 0)
        os.fsync(fd)
        ours = True
        yield record
    finally:
        if ours:  # deleted before the lock goes: a waiter on this file then starts again
            path.unlink(missing_ok=True)
        os.close(fd)


@contextlib.contextmanager
def hold_output(out: str | Path, command: str) -> Iterator[Path]:
    """Create the output folder ``out`` (:func:`panto_doe.io.output_folder`) and hold it
    for the block: the folder of a command other than ``run`` and ``design`` (``simulate``,
    ``analyze``, ``en50318``, ``compare``, ``discrepancy``), named ``(command)`` as the owner's
    study. Yields the folder."""
    folder = output_folder(out)
    with own_folder(folder, study=f"({command})"):
        yield folder


__all__ = ["OWNER_FILE", "describe", "hold_output", "own_folder"]
