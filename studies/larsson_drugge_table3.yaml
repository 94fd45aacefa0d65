# The reference study: the paper's 2^4 full factorial (Larsson & Drugge, Table 3).
# Factors C, K, F, S on the Table 2 ranges (new / used / worn head suspensions), 220 km/h,
# 12 spans with the two intermediate spans evaluated, response = sum over both collector
# strips of the standard deviation of the contact force.
name: larsson_drugge_table3
description: >
  2^4 full factorial of the head-suspension parameters of Table 2 at 220 km/h,
  reproducing Table 3 of Larsson & Drugge (response: σ_front + σ_rear).
reference: larsson_drugge_table3
model:
  parameter_set: larsson_drugge_table1
run:
  speed_kmh: 220            # seed: "The factorial design study was performed for a speed of 220 km/h"
  n_spans: 12               # seed: "run for 12 spans"
  eval_spans: [5, 7]        # seed: "evaluated for the two intermediate spans"
  lowpass_hz: 0             # Larsson & Drugge read the unfiltered contact force (eq. 1, Table 3, Figs. 8-9): so does this reproduction
factors:                    # ranges: Larsson & Drugge Table 2 (min = −, max = +)
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m,
     description: viscous damping of each head suspension}
  - {name: K, path: head_suspension.stiffness_N_per_m, low: 950.0, high: 1250.0, unit: N/m,
     description: spring stiffness of each head suspension}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N,
     description: friction of each head suspension}
  - {name: S, path: head_suspension.end_stop_distance_m, low: 0.03, high: 0.04, unit: m,
     description: distance to the end stop}
design:
  type: full_factorial_2level
  seed: 220
responses: [sum_std_N, total.mean_N, total.std_N]
analysis:
  models: [effects, anova]
  pooling: {rule: order, order: 3}   # pool the 3- and 4-factor interactions (5 df)
execution:
  backend: local
  timeout_s: 600
  retries: 1
