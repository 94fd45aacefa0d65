# Global sensitivity over the paper's Table 2 ranges plus speed: a 40-point Latin hypercube
# (scipy.stats.qmc, random-cd optimised), standardised regression coefficients and partial
# (rank) correlations, and a quadratic response surface over the five inputs.
name: lhs_sensitivity
description: >
  Latin hypercube over C, K, F, S (Table 2) and speed 150–300 km/h (the paper's speed range).
model:
  parameter_set: larsson_drugge_table1
run:
  n_spans: 12
  eval_spans: [5, 7]
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: K, path: head_suspension.stiffness_N_per_m, low: 950.0, high: 1250.0, unit: N/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
  - {name: S, path: head_suspension.end_stop_distance_m, low: 0.03, high: 0.04, unit: m}
  - {name: v, path: run.speed_kmh, low: 150.0, high: 300.0, unit: km/h}
design:
  type: lhs
  options: {samples: 40}   # 8 points per input; 40 > 21 terms of the full quadratic in 5 inputs
  seed: 2026
responses: [sum_std_N, total.stat_min_N]
analysis:
  models: [sensitivity, response_surface]
execution:
  backend: local
  timeout_s: 600
