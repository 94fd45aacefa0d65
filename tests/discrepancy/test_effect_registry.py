"""The effect registry: an effect declares everything the search needs."""

from __future__ import annotations

import numpy as np

from panto_doe.discrepancy import rig_fast
from panto_doe.discrepancy.effects import LIBRARY, effects_for, force_terms
from panto_doe.discrepancy.stribeck import EXCESS, STRIBECK, VELOCITY, stribeck_force
from panto_doe.model.rig import RigConditions
from panto_doe.model.suspension import HeadSuspension

SUSP = HeadSuspension(10.0, 1000.0, 0.0335, 7550.0, 2.6, 0.3)
RIG = RigConditions(0.8, 25.0, 0.025)


def test_every_effect_declares_change_and_fixed_seeds_within_its_bounds():
    for eff in LIBRARY:
        assert eff.change in ("drift", "physics", "measurement")
        for seed in eff.seeds:
            for p in eff.params:
                if p.name in seed:
                    assert p.lower <= seed[p.name] <= p.upper, (eff.name, p.name)


def test_stribeck_is_registered_for_the_rigs_and_brings_its_force_term():
    assert STRIBECK in effects_for("free_decay")
    assert STRIBECK in effects_for("force_displacement")
    values = {EXCESS: 0.5, VELOCITY: 5e-3}
    assert len(force_terms(values)) == 1
    assert force_terms({}) == []
    # breakaway: F_S at a creeping speed (well above v_reg), gone far above v_S
    assert stribeck_force(values, np.array([1e-3]))[0] > 0.45
    assert abs(stribeck_force(values, np.array([0.05]))[0]) < 1e-12


def test_the_fast_rig_adds_an_effects_own_term():
    """A Stribeck term changes where a sticking decay comes to rest; F_S = 0 changes
    nothing (the table is the same law)."""
    t = np.arange(0.0, 3.0, 2e-3)
    base = rig_fast.simulate_free_decay(SUSP, RIG, t)

    def term(excess):
        return (lambda v: stribeck_force({EXCESS: excess, VELOCITY: 5e-3}, v),)

    assert np.array_equal(base, rig_fast.simulate_free_decay(SUSP, RIG, t, extra=term(0.0)))
    moved = rig_fast.simulate_free_decay(SUSP, RIG, t, extra=term(0.5))
    # measured 0.22 mm; 0.1 mm is three times the noise of a record (0.2 % of its 16 mm range)
    assert np.max(np.abs(moved - base)) > 1e-4
