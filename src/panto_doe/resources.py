"""Where the shipped data and studies live — the one module that knows.

The repository's top-level ``data/`` and ``studies/`` folders are installed as the packages
``panto_doe.data`` and ``panto_doe.studies`` (``[tool.setuptools] package-dir`` in
pyproject.toml): a wheel copies them into the package, an editable install maps them to the
checkout. Everything here goes through :func:`importlib.resources.files`, so it is the same
in both. Nothing is read at import.

Installed packages are plain folders (pip never imports from a zip), so the functions return
:class:`pathlib.Path`: relative paths inside a shipped experiment or study (``data:
../measurements/x.csv``) resolve against the file's own folder inside the package.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from panto_doe.errors import InputError, nearest

DATA_PACKAGE = "panto_doe.data"
STUDIES_PACKAGE = "panto_doe.studies"
YAML_SUFFIXES = (".yaml", ".yml")
#: The parameter set used when none is named: the paper's Table 1 pantograph on the lumped
#: catenary (``data/parameter_sets/larsson_drugge_table1.yaml``).
DEFAULT_PARAMETER_SET = "larsson_drugge_table1"


def _folder(package: str) -> Path:
    try:
        root = files(package)
    except ModuleNotFoundError:  # an editable install made before data/ became package data
        raise ModuleNotFoundError(
            f"{package} is not installed: reinstall panto_doe (pip install -e . or pip install .)"
            " so that data/ and studies/ are mapped into the package",
            name=package,
        ) from None
    if not isinstance(root, Path):  # only a zip import gives anything else
        raise RuntimeError(
            f"{package} is not a folder on disk ({root!r}); install panto_doe with pip"
        )
    return root


def data_dir() -> Path:
    """The shipped ``data/`` folder."""
    return _folder(DATA_PACKAGE)


def parameter_set_dir() -> Path:
    """Folder of the shipped parameter sets, ``NAME.yaml``."""
    return data_dir() / "parameter_sets"


def table2_ranges_file() -> Path:
    """The paper's Table 2 ranges (``data/table2_ranges.yaml``)."""
    return data_dir() / "table2_ranges.yaml"


def experiments_dir() -> Path:
    """Folder of the example experiments of the discrepancy workflow, ``NAME.yaml``."""
    return data_dir() / "experiments"


def measurements_dir() -> Path:
    """Folder of the example measurements the experiments point to."""
    return data_dir() / "measurements"


def studies_dir() -> Path:
    """Folder of the shipped study files, ``NAME.yaml``."""
    return _folder(STUDIES_PACKAGE)


def _names(folder: Path) -> dict[str, Path]:
    if not folder.is_dir():
        return {}
    return {p.stem: p for p in sorted(folder.iterdir()) if p.suffix in YAML_SUFFIXES}


def shipped_studies() -> dict[str, Path]:
    """Shipped studies by name (file stem) → file."""
    return _names(studies_dir())


def shipped_experiments() -> dict[str, Path]:
    """Shipped example experiments by name (file stem) → file."""
    return _names(experiments_dir())


def _resolve(reference: str | Path, shipped: dict[str, Path], what: str) -> Path:
    """``reference`` if it exists or has a folder part (the caller reads it or reports it);
    else the shipped file of that name, with or without ``.yaml``; else an InputError naming
    the nearest shipped name and all of them. A path is never replaced by a shipped file."""
    path = Path(reference)
    name = path.stem if path.suffix in YAML_SUFFIXES else path.name
    if path.exists():
        return path  # the caller reads it (or says "is a folder")
    if path.parent != Path("."):
        if name in shipped:  # e.g. studies/NAME.yaml typed outside the checkout
            raise InputError(
                f"file not found; a shipped {what} has that name: give '{name}' alone to use it",
                file=str(path),
                allowed=f"an existing file or a shipped {what} name",
            )
        return path  # the caller says "file not found"
    if name in shipped:
        return shipped[name]
    guess = nearest(name, list(shipped))
    hint = f"; did you mean '{guess}'?" if guess else ""
    raise InputError(
        f"no such file and no shipped {what} of that name{hint}",
        field=what,
        value=str(reference),
        allowed="a YAML path or one of " + (", ".join(shipped) or "(none shipped)"),
    )


def resolve_study(reference: str | Path) -> Path:
    """The study file ``reference`` names: an existing path, or a shipped study's name."""
    return _resolve(reference, shipped_studies(), "study")


def resolve_experiment(reference: str | Path) -> Path:
    """The experiment file ``reference`` names: an existing path, or a shipped example's
    name (e.g. ``free_decay_friction``)."""
    return _resolve(reference, shipped_experiments(), "experiment")
