"""Atomic file writing (write to a temporary file in the same folder, then rename), the
strict JSON every stage writes, and the check of an output folder before any work is done."""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from panto_doe.errors import InputError

#: What an output folder must be, as error messages state it.
OUTPUT_FOLDER_ALLOWED = "a folder where files can be written (created when missing)"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` so that readers never see a half-written file."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; give the usual file mode
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return target


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def _is_numpy(value: object) -> bool:
    """Whether ``value`` is a numpy scalar or array (numpy is only looked up: nothing can be
    one before numpy is imported, and this module imports it for no one)."""
    np = sys.modules.get("numpy")
    return np is not None and isinstance(value, np.integer | np.floating | np.bool_ | np.ndarray)


def json_default(value: object) -> object:
    """A value JSON has no type for: numpy scalars and arrays as plain Python, the rest as
    text."""
    if _is_numpy(value):
        return value.tolist()  # a numpy scalar's tolist() is its Python scalar
    return str(value)


def strict_json(value: object) -> object:
    """``value`` with NaN and ±inf replaced by None (JSON null), recursively."""
    if isinstance(value, dict):
        return {str(k): strict_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [strict_json(v) for v in value]
    if _is_numpy(value):
        return strict_json(json_default(value))
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps_strict(payload: object) -> str:
    """Strict JSON text (no NaN/Infinity: null), indented."""
    return json.dumps(strict_json(payload), indent=2, default=json_default, allow_nan=False)


def write_json(path: str | os.PathLike[str], payload: object) -> Path:
    """Write ``payload`` as strict JSON (:func:`dumps_strict`, a final newline) atomically."""
    return atomic_write_text(path, dumps_strict(payload) + "\n")


def output_folder(path: str | os.PathLike[str], option: str = "--out") -> Path:
    """Create the output folder ``path`` if missing and check that files can be written in it.

    Called before any heavy work, so that a file in the way or a read-only folder is bad
    input (exit 2), not a failure after the run.

    Raises
    ------
    InputError
        Naming the folder, the option, what is wrong and what is allowed.
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise InputError(
            "is a file, not a folder", file=str(folder), field=option, allowed=OUTPUT_FOLDER_ALLOWED
        )
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".write-check.", suffix=".tmp")
        os.close(fd)
        os.unlink(probe)
    except OSError as error:
        raise InputError(
            f"cannot write in this folder: {error.strerror or error}",
            file=str(folder),
            field=option,
            allowed=OUTPUT_FOLDER_ALLOWED,
        ) from None
    return folder


def parquet_available() -> bool:
    """Whether pyarrow is installed (Parquet copies of the results tables are written)."""
    import importlib.util

    return importlib.util.find_spec("pyarrow") is not None


def write_table(path: str | os.PathLike[str], frame: Any) -> list[Path]:
    """Write a results table as CSV at ``path`` (``….csv``) and, when pyarrow is installed,
    as Parquet beside it (``….parquet``, same columns, no index); atomically, both.

    The CSV is always written; without pyarrow the Parquet copy is skipped silently. Object
    columns pyarrow cannot type (numbers mixed with text) are stored as text.
    """
    target = Path(path)
    written = [atomic_write_text(target, frame.to_csv(index=False))]
    if not parquet_available():
        return written
    import io

    import pyarrow as pa

    buffer = io.BytesIO()
    try:
        frame.to_parquet(buffer, index=False, engine="pyarrow")
    except (pa.ArrowInvalid, pa.ArrowTypeError):
        from pandas.api.types import is_object_dtype

        mixed = frame.copy()
        for column in [c for c in mixed.columns if is_object_dtype(mixed[c])]:
            mixed[column] = mixed[column].map(lambda v: None if v is None else str(v))
        buffer = io.BytesIO()
        mixed.to_parquet(buffer, index=False, engine="pyarrow")
    written.append(atomic_write_bytes(target.with_suffix(".parquet"), buffer.getvalue()))
    return written


#: Significant digits of a written time series: a relative rounding of at most 5e-9, far
#: below the solver's Newton relative tolerance (``RunConditions.newton_relative_tolerance``,
#: 1e-5), so no digit the solution resolves is lost. Full precision (17 digits, pandas'
#: default) made the file larger and slower to write.
TIMESERIES_DIGITS = 9


def timeseries_csv(columns: Any) -> str:
    """CSV text of a numeric time series: a header line, then one row per sample with
    :data:`TIMESERIES_DIGITS` significant digits.

    ``columns`` maps each column name to its values (a dict of arrays, or a DataFrame of
    float columns, whose index is not written).
    """
    import io

    import numpy as np

    buffer = io.StringIO()
    np.savetxt(
        buffer,
        np.column_stack([np.asarray(columns[name], dtype=float) for name in columns]),
        fmt=f"%.{TIMESERIES_DIGITS}g",
        delimiter=",",
        header=",".join(map(str, columns)),
        comments="",
    )
    return buffer.getvalue()
