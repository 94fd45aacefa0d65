"""Pantograph components: the current collectors a catenary kind carries.

A pantograph kind is one module that declares everything about itself — its parameter
groups (frozen dataclasses) and how it adds itself to an Exudyn system — in a ``KIND``
(:class:`panto_doe.model.interface.PantographKind`), and one line in
:data:`PANTOGRAPH_KINDS`:

- ``wbl88`` (:mod:`.wbl88`): the 3D rigid-body WBL88/X2 pantograph (groups
  ``head_suspension``, ``frame``, ``head``; geometry :mod:`.wbl88_geometry`);
- ``lumped_mass`` (:mod:`.lumped_mass`): masses in series (group ``lumped_pantograph``).

Each kind is handed its own groups and returns one contact point per collector strip
(:class:`panto_doe.model.interface.ContactPoint`) and a reader of its columns.
"""

from __future__ import annotations

from panto_doe.model.interface import PantographKind
from panto_doe.model.pantograph import lumped_mass, wbl88

PANTOGRAPH_KINDS: dict[str, PantographKind] = {k.name: k for k in (wbl88.KIND, lumped_mass.KIND)}

__all__ = ["PANTOGRAPH_KINDS"]
