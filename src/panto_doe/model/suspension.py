"""The head-suspension law's parameters: one dataclass for the pantograph and the rig.

:class:`HeadSuspension` is the ``head_suspension`` group of a WBL88 parameter set (every
field given there, with its source) and the ``suspension:`` block of a rig experiment file
(the fields with a default may be left out there). Force law:
:func:`panto_doe.model.forces.suspension_force`. A leaf: it imports only the field
declarations.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from panto_doe.model.fields import nonneg, positive


@dataclass(frozen=True)
class HeadSuspension:
    """One head suspension (leaf spring + link) between head frame and strip (paper, Fig. 3-4).

    The defaults of the optional fields are the rig's choices, not values of the paper (a
    parameter set gives every field):
    ``friction_regularisation_velocity_m_per_s = 1e-4`` (assumed: 96 % of F at 0.2 mm/s,
    a hundredth of the rig's peak velocities, so the tanh law follows Coulomb friction that
    other tools may model exactly), ``end_stop_smoothing_m = 2e-5`` (assumed: the rig's
    definition has a sharp kink at S; rounded over ±0.02 mm the force differs from it by at
    most (K_B − K)·e/4 ≈ 0.03 N, while the pantograph's ±0.2 mm
    (data/model_assumptions.md) would differ by 0.33 N — the one-DOF rig's Newton iteration
    converges on the sharper kink), ``progressive_stiffness_N_per_m3 = 0`` and
    ``quadratic_damping_Ns2_per_m2 = 0`` (off),
    ``top_stop_stiffness_N_per_m = 1e7`` (assumed: "stiff" — 10⁴ × K of Larsson & Drugge
    Table 1, a penetration of ≈ 0.1 mm at 0.5 m/s with 0.8 kg, so the stop acts as rigid and
    elastic).
    """

    preload_N: float = nonneg()
    stiffness_N_per_m: float = nonneg()
    end_stop_distance_m: float = positive()
    end_stop_stiffness_N_per_m: float = nonneg()
    viscous_damping_Ns_per_m: float = nonneg()
    friction_N: float = nonneg()
    friction_regularisation_velocity_m_per_s: float = positive(1e-4)
    end_stop_smoothing_m: float = positive(2e-5)
    progressive_stiffness_N_per_m3: float = nonneg(0.0)
    quadratic_damping_Ns2_per_m2: float = nonneg(0.0)
    top_stop_stiffness_N_per_m: float = positive(1e7)

    def with_values(self, values: dict[str, float]) -> HeadSuspension:
        """Copy with some fields replaced (unknown names raise KeyError)."""
        unknown = set(values) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            raise KeyError(f"unknown suspension fields {sorted(unknown)}")
        return dataclasses.replace(self, **{k: float(v) for k, v in values.items()})

    def to_dict(self) -> dict[str, float]:
        """All fields as a plain dict."""
        return dataclasses.asdict(self)

    def law(self) -> HeadSuspension:
        """Parameters as :func:`suspension_force` reads them (see :func:`end_stop_stiffness`)."""
        kb = end_stop_stiffness(self.end_stop_stiffness_N_per_m, self.stiffness_N_per_m)
        return dataclasses.replace(self, end_stop_stiffness_N_per_m=kb)


def end_stop_stiffness(end_stop_stiffness_N_per_m: float, stiffness_N_per_m: float) -> float:
    """The stiffness beyond the end stop as the force law reads it: K_B = 0 in a rig or
    experiment file means "no separate end stop", i.e. the spring K goes on past S."""
    return end_stop_stiffness_N_per_m if end_stop_stiffness_N_per_m != 0.0 else stiffness_N_per_m


#: Fields of the experiment file's ``suspension:`` block: those of :class:`HeadSuspension`
#: without a default, and the optional law options (0 = off for the progressive and
#: quadratic terms).
SUSPENSION_FIELDS: tuple[str, ...] = tuple(
    f.name for f in dataclasses.fields(HeadSuspension) if f.default is dataclasses.MISSING
)
OPTIONAL_SUSPENSION_FIELDS: tuple[str, ...] = tuple(
    f.name for f in dataclasses.fields(HeadSuspension) if f.default is not dataclasses.MISSING
)
