# What could move each EN 50318:2002 miss at 300 km/h: a 2^(12-8) resolution III fractional
# factorial over the inputs of en50318_2002_reference whose source class is `assumed` or
# `public implementation` (docs/validation.md, "What could move each miss"), the EN 50318
# quantities of this speed as responses (contact loss in runs.csv, see below). The 250 km/h twin:
# en50318_misses_250kmh.yaml. Resolution III: main effects are aliased with two-factor
# interactions (16 runs for 12 factors).
# Each range, with its argument (the base value of the reference set is inside every one):
#   m_sa   steady-arm mass 0.5-2 kg: assumed (no value found in literature; Wang et al.,
#          IEEE Trans. Power Delivery, model the steady and registration arms as masses
#          without printing them); half to twice the set's 1 kg
#   k_sa   steady-arm stiffness 150-600 N/m: public implementation (faraway, 300 N/m),
#          no literature value found; half to twice
#   k_ms   messenger-support stiffness 25-100 kN/m: public implementation (faraway,
#          50 kN/m), no literature value found; half to twice
#   k_d    dropper stiffness 100-200 kN/m: literature, Wang et al. Table I (1e5 N/m) and the
#          2015 benchmark's dropper EA of 200 kN over a ~1 m dropper (vivek-nexus UI)
#   m_cw   contact-wire clamp mass 0.1-0.25 kg: assumed around the benchmark's 0.165 kg
#   m_mw   messenger clamp mass 0.1-0.25 kg: assumed around the benchmark's 0.195 kg
#   m_d    dropper mass 0.075-0.145 kg: literature, 0.117 kg/m (2015 benchmark) to
#          0.14 kg/m (Wang et al. Table I) times the line's dropper lengths 0.64-1.03 m
#   e      encumbrance 1.2-1.6 m: 1.2 m the 2015 benchmark (public implementation), 1.6 m
#          Wang et al. Table I (literature)
#   k_c    contact stiffness 25-100 kN/m: assumed, half to twice the set's 50 kN/m (no
#          source gives one for EN 50318)
#   alpha  Rayleigh mass coefficient 0.03-0.12 1/s and
#   beta   Rayleigh stiffness coefficient 3.79e-5-1.516e-4 s: damping ratio 0.0025-0.01 at
#          1 and 20 Hz, half to twice faraway's 0.005 (public implementation)
#   F0     static force 110-120 N: the EN 50318 F_m range (assumed: the mean force equals it)
name: en50318_misses_300kmh
description: >
  EN 50318:2002 reference model at 300 km/h: effects of the 12 assumed or public-implementation
  inputs on the EN 50318 quantities (2^(12-8) resolution III).
model:
  parameter_set: en50318_2002_reference
run:
  speed_kmh: 300
  n_spans: 10               # the reference line, as panto-doe en50318
  eval_spans: [4, 6]        # its two middle spans, as panto-doe en50318
  time_step_s: 0.00025      # set explicitly: the step the recorded EN 50318 values were run at
  lowpass_hz: 20            # EN 50318's band, set explicitly
factors:
  - {name: F0, path: lumped_pantograph.static_force_N, low: 110.0, high: 120.0, unit: N}
  - {name: k_ms, path: catenary.messenger_support_stiffness_N_per_m, low: 25000.0, high: 100000.0, unit: N/m}
  - {name: m_sa, path: catenary.steady_arm_mass_kg, low: 0.5, high: 2.0, unit: kg}
  - {name: k_c, path: catenary.contact_stiffness_N_per_m, low: 25000.0, high: 100000.0, unit: N/m}
  - {name: k_d, path: catenary.dropper_stiffness_N_per_m, low: 100000.0, high: 200000.0, unit: N/m}
  - {name: alpha, path: catenary.rayleigh_mass_coefficient_per_s, low: 0.03, high: 0.12, unit: 1/s}
  - {name: beta, path: catenary.rayleigh_stiffness_coefficient_s, low: 3.79e-5, high: 1.516e-4, unit: s}
  - {name: k_sa, path: catenary.steady_arm_stiffness_N_per_m, low: 150.0, high: 600.0, unit: N/m}
  - {name: m_d, path: catenary.dropper_mass_kg, low: 0.075, high: 0.145, unit: kg}
  - {name: m_cw, path: catenary.contact_wire_clamp_mass_kg, low: 0.1, high: 0.25, unit: kg}
  - {name: m_mw, path: catenary.messenger_wire_clamp_mass_kg, low: 0.1, high: 0.25, unit: kg}
  - {name: e, path: catenary.encumbrance_m, low: 1.2, high: 1.6, unit: m}
design:
  type: fractional_factorial
  options:
    generators:   # base F0, k_ms, m_sa, k_c (expected largest: fewest aliases)
      - 'k_d = F0*k_ms*m_sa'
      - 'alpha = F0*k_ms*k_c'
      - 'beta = F0*m_sa*k_c'
      - 'k_sa = k_ms*m_sa*k_c'
      - 'm_d = F0*k_ms*m_sa*k_c'
      - 'm_cw = F0*k_ms'
      - 'm_mw = F0*m_sa'
      - 'e = F0*k_c'
  seed: 27
responses:
  - uplift_at_support_max_mm
  - total.std_N
  - total.stat_min_N
  - total.stat_max_N
  - total.max_N
  - total.mean_N
  - total.min_N
# contact loss (the 16th quantity of the two speeds) is in runs.csv with every metric; it is
# 0 in every run of the reference design space, and a response without variation has no
# effects to analyse (Lenth's pseudo standard error is undefined)
analysis:
  models: [effects, anova]
  pooling: {rule: lenth}    # 15 contrasts, no replicates: pool what Lenth's ME calls inactive
execution:
  backend: local
  workers: 1                # two shared cores
  timeout_s: 900
output: results/en50318_misses_300kmh
