name: en50318_2002_reference
description: >
  EN 50318:2002 (Annex A) reference model as far as open sources give it: a 60 m simple
  catenary on the finite-element line and the two-mass reference pantograph. The standard's
  Annex A could not be read here (docs/en50318_reference_sources.md), so no value is of class
  `standard`: each names its class (`public implementation`: which repository and file;
  `assumed`: the physical argument) and was set before the first comparison with the
  acceptance ranges, never tuned to them.
parameters:
  lumped_pantograph:
    masses_kg: {value: [7.2, 15.0], class: public implementation, source: "GitHub ChandraguptSharma07/faraway backend/sim/parameters.py (it calls them EN 50318:2002 values and cites nothing; docs/en50318_reference_sources.md): head m1, frame m2"}
    stiffnesses_N_per_m: {value: [4200.0, 50.0], class: public implementation, source: "faraway backend/sim/parameters.py: k1 head-frame, k2 frame-ground"}
    dampings_Ns_per_m: {value: [10.0, 90.0], class: public implementation, source: "faraway backend/sim/parameters.py: c1 head-frame, c2 frame-ground"}
    static_force_N: {value: 115.0, class: assumed, source: "assumed: Annex A's value not found; without aerodynamic force the mean contact force equals the static force by equilibrium, so the F_m range 110-120 N fixes it to +-5 N; its centre taken (F_m is therefore no test of the code); sensitivity in the en50318 report"}
    aero_uplift_coefficient_N_per_kmh2: {value: 0.0, class: assumed, source: "assumed: the reference case is a constant uplift (F_m range equal at 250 and 300 km/h)"}
  catenary:
    model: fe
    span_length_m: {value: 60.0, class: public implementation, source: "faraway backend/catenary/parameters.py (which attributes it to a 60 m simple-catenary benchmark, doi:10.1080/00423114.2022.2085586, not to EN 50318)"}
    encumbrance_m: {value: 1.2, class: public implementation, source: "GitHub vivek-nexus/pantograph-catenary-model-ui constants/defaultsValues.js, its defaults for the 2015 pantograph-catenary benchmark (Bruni et al., Vehicle System Dynamics 53(3)); no EN 50318 value found"}
    presag_m: {value: 0.055, class: public implementation, source: "faraway backend/catenary/parameters.py (55 mm); the same in vivek-nexus/pantograph-catenary-model-ui for the 2015 benchmark"}
    stagger_m: {value: 0.2, class: assumed, source: "assumed: +-0.2 m; no effect on the lumped-mass pantograph (no lateral extent)"}
    dropper_positions_m: {value: [5.0, 10.5, 17.0, 23.5, 30.0, 36.5, 43.0, 49.5, 55.0], class: public implementation, source: "faraway backend/catenary/parameters.py (9 droppers a span)"}
    contact_wire_tension_N: {value: 20000.0, class: public implementation, source: "faraway backend/catenary/parameters.py"}
    contact_wire_mass_kg_per_m: {value: 1.35, class: public implementation, source: "faraway backend/catenary/parameters.py"}
    contact_wire_bending_stiffness_Nm2: {value: 195.0, class: public implementation, source: "faraway backend/catenary/parameters.py"}
    messenger_wire_tension_N: {value: 16000.0, class: public implementation, source: "faraway backend/catenary/parameters.py"}
    messenger_wire_mass_kg_per_m: {value: 1.07, class: public implementation, source: "faraway backend/catenary/parameters.py"}
    messenger_wire_bending_stiffness_Nm2: {value: 131.7, class: public implementation, source: "faraway backend/catenary/parameters.py"}
    dropper_stiffness_N_per_m: {value: 100000.0, class: public implementation, source: "faraway backend/catenary/parameters.py (tension only here); the same 1e5 N/m in Wang et al., IEEE Trans. Power Delivery, Table I, for their own line"}
    dropper_mass_kg: {value: 0.1, class: assumed, source: "assumed: ~1 m of 10 mm2 bronze dropper wire plus eyes (0.117 kg/m in the 2015 benchmark's defaults of vivek-nexus/pantograph-catenary-model-ui)"}
    contact_wire_clamp_mass_kg: {value: 0.165, class: public implementation, source: "vivek-nexus/pantograph-catenary-model-ui constants/defaultsValues.js (its 2015 benchmark defaults); no EN 50318 value found"}
    messenger_wire_clamp_mass_kg: {value: 0.195, class: public implementation, source: "vivek-nexus/pantograph-catenary-model-ui constants/defaultsValues.js (its 2015 benchmark defaults); no EN 50318 value found"}
    steady_arm_stiffness_N_per_m: {value: 300.0, class: public implementation, source: "faraway backend/catenary/parameters.py (steady-arm stiffness)"}
    steady_arm_mass_kg: {value: 1.0, class: assumed, source: "assumed: light-alloy registration arm, ~1 kg effective at the contact wire"}
    messenger_support_stiffness_N_per_m: {value: 50000.0, class: public implementation, source: "faraway backend/catenary/parameters.py"}
    rayleigh_mass_coefficient_per_s: {value: 0.0599, class: assumed, source: "assumed: damping ratio 0.005 (faraway backend/catenary/parameters.py) at 1 Hz and 20 Hz, the band the standard evaluates: alpha = 2 zeta w1 w2/(w1 + w2)"}
    rayleigh_stiffness_coefficient_s: {value: 7.58e-5, class: assumed, source: "assumed: as alpha, beta = 2 zeta/(w1 + w2)"}
    contact_stiffness_N_per_m: {value: 50000.0, class: assumed, source: "assumed: no source found gives a contact stiffness for EN 50318; faraway uses 50 kN/m and calls it an explicit assumption, not reference data. It only has to be stiff against the line (2.2-4.1 kN/m, fe.elasticity_m_per_N at mid-span and support): the penalty spring takes < 8 % of the displacement"}
    contact_smoothing_m: {value: 0.00002, class: assumed, source: "assumed: 0.02 mm C1 rounding of contact onset for Newton (1 N of force scale), as the lumped line"}
    element_length_m: {value: 1.0, class: assumed, source: "assumed: numerical; halving it changes the EN 50318 statistics by less than the convergence tolerance (tests/model/test_fe_catenary.py)"}
