"""Catenary components: the overhead line the pantograph builder talks to.

A catenary kind is one module that declares everything about itself — its parameter block
(a frozen dataclass, the ``catenary`` group of a parameter set with ``model: <kind>``), its
cross-field checks, and how it adds itself to an Exudyn system — and one line in
:data:`CATENARY_KINDS`:

- ``lumped`` (:mod:`.lumped`): the paper's two lumped masses on springs K_c(x), Y(x).
- ``fe`` (:mod:`.fe`): contact and messenger wire as tensioned Euler–Bernoulli beams,
  tension-only droppers, steady arms, supports (finite elements, EN 50318-type).
- ``fe_modal`` (:mod:`.fe_modal`): the same line reduced to its modes up to a cut-off, with
  the dropper slackening and the moving contact as forces projected onto them.

The interface (:class:`panto_doe.model.interface.CatenaryKind`): the pantograph builder
hands the catenary one :class:`~panto_doe.model.interface.ContactPoint` per collector strip
(a coordinate marker measuring the contact point's absolute height, its position along the
line at t = 0, its static force); the catenary adds
its items, the contact elements and their sensors, and returns a reader of its time-series
columns (``contact_force_{name}_N`` for every contact point plus its own columns).
"""

from __future__ import annotations

from panto_doe.model.catenary import fe, fe_modal, lumped
from panto_doe.model.interface import CatenaryKind

CATENARY_KINDS: dict[str, CatenaryKind] = {k.name: k for k in (lumped.KIND, fe.KIND, fe_modal.KIND)}
DEFAULT_KIND = "lumped"  # the paper's model, and the kind of a block without ``model:``

__all__ = ["CATENARY_KINDS", "DEFAULT_KIND"]
