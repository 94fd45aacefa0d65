# Response surface of σ_front + σ_rear in the two dominant factors of Table 3, C and F, at
# 220 km/h: a rotatable central composite design. Inscribed, so that the axial points sit on
# the Table 2 bounds (a circumscribed CCD would need C = 5.5 − 1.414 × 4.5 < 0 Ns/m).
# One centre point: the simulation is deterministic, so repeated centre points would be
# identical and carry no pure error.
name: ccd_C_F_220kmh
description: >
  Rotatable inscribed central composite design in C and F (Table 2 ranges) at 220 km/h.
model:
  parameter_set: larsson_drugge_table1
run:
  speed_kmh: 220
  n_spans: 12
  eval_spans: [5, 7]
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
design:
  type: ccd
  options: {kind: inscribed, alpha: rotatable, center_points: 1}
  seed: 22
responses: [sum_std_N, total.stat_min_N]
analysis:
  models: [response_surface]
  # Both responses at once (Derringer-Suich desirability), limits set from the paper and the
  # standard, not from the runs: sigma_front + sigma_rear from 0 N (a constant contact force,
  # d = 1) to the largest of the paper's 16 Table 3 values (55 N, d = 0); F_m - 3 sigma from
  # 0 N (the paper's contact-loss criterion, d = 0) to 40 N (top of EN 50318's F_m - 3 sigma
  # range at 250 km/h, d = 1). Searched within the runs' circle (region: design).
  optimize:
    goals:
      - {response: sum_std_N, goal: minimize, low: 0.0, high: 55.0}
      - {response: total.stat_min_N, goal: maximize, low: 0.0, high: 40.0}
execution:
  backend: local
  timeout_s: 600
