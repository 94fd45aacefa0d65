# A 200-point Latin hypercube over the Table 2 head-suspension ranges at 220 km/h on the
# lumped line, read in the standards' 0–20 Hz band (the default): the many-run study a
# sensitivity analysis of worn suspensions needs, at the cost of the step verified for that
# band (docs/time_steps.md).
name: lhs_table2_200
description: >
  Latin hypercube of 200 points over C, K, F, S (Table 2 of Larsson & Drugge) at 220 km/h,
  statistics of the 0–20 Hz contact force over the two middle spans; SRC/PCC/PRCC and a
  quadratic response surface.
model:
  parameter_set: larsson_drugge_table1
run:
  speed_kmh: 220            # Larsson & Drugge's factorial speed
  n_spans: 12
  eval_spans: [5, 7]
factors:                    # ranges: Table 2 of Larsson & Drugge (min, max)
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: K, path: head_suspension.stiffness_N_per_m, low: 950.0, high: 1250.0, unit: N/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
  - {name: S, path: head_suspension.end_stop_distance_m, low: 0.03, high: 0.04, unit: m}
design:
  type: lhs
  options: {samples: 200}   # 50 points per input: the quadratic surface's 15 terms 13x over
  seed: 2026
responses: [sum_std_N, total.std_N, total.stat_min_N]
analysis:
  models: [sensitivity, response_surface]
execution:
  backend: local
  timeout_s: 600
