"""Lazy package exports (PEP 562): a name is imported from its module on first use.

A package ``__init__`` declares which module defines each public name and gets its
``__getattr__``, ``__dir__`` and ``__all__`` from :func:`lazy_exports`, so importing the
package costs nothing and a command loads only the modules it uses (a study worker does
not import statsmodels, ``panto-doe validate`` does not import exudyn).
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any


def lazy_exports(
    package: str, exports: Mapping[str, Sequence[str]]
) -> tuple[Callable[[str], Any], Callable[[], list[str]], list[str]]:
    """``(__getattr__, __dir__, __all__)`` of ``package`` for ``{module: (names, …)}``.

    Module names are absolute; a name imported once is stored in the package, so later
    look-ups are plain attribute reads.
    """
    module_of = {name: module for module, names in exports.items() for name in names}

    def __getattr__(name: str) -> Any:
        try:
            module = module_of[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(module), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(module_of))

    return __getattr__, __dir__, sorted(module_of)
