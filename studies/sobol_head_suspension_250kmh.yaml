# Sobol' indices of the contact force's sigma and of F_m - 3 sigma over the six
# head-suspension parameters of the WBL88 (Table 1 set) at 250 km/h on the lumped line:
# Saltelli's sample (SALib), N = 64 base points, first and total order, 64 x (6 + 2) = 512
# runs. Ranges: C, K, F, S are the paper's Table 2 (new, used and worn pantographs); the
# paper gives no range of P and K_B (see each factor's description).
name: sobol_head_suspension_250kmh
description: >
  Variance-based sensitivity (S1, ST with 95 % bootstrap intervals) of the total contact
  force's sigma (0-20 Hz) and of F_m - 3 sigma to P, K, K_B, S, C, F of the head suspension, WBL88
  Table 1 set, 250 km/h, lumped line, 12 spans with spans 5-7 evaluated.
model:
  parameter_set: larsson_drugge_table1
run:
  speed_kmh: 250
  n_spans: 12
  eval_spans: [5, 7]
  lowpass_hz: 20  # the standards' 0–20 Hz band (EN 50317/50318/50367), stated
  # the step: the one verified for this band on the lumped line (5e-4 s, docs/time_steps.md)
factors:
  - {name: P, path: head_suspension.preload_N, low: 5.0, high: 20.0, unit: N,
     description: "assumed: the preloads at which K keeps the paper's sign of its effect (feasibility probe, data/model_assumptions.md)"}
  - {name: K, path: head_suspension.stiffness_N_per_m, low: 950.0, high: 1250.0, unit: N/m,
     description: "paper Table 2"}
  - {name: K_B, path: head_suspension.end_stop_stiffness_N_per_m, low: 6520.0, high: 8580.0, unit: N/m,
     description: "assumed: no range in the paper; Table 1's 7550 N/m +- 13.6 %, the relative half-width of Table 2's K range (950-1250 N/m about 1100)"}
  - {name: S, path: head_suspension.end_stop_distance_m, low: 0.03, high: 0.04, unit: m,
     description: "paper Table 2"}
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m,
     description: "paper Table 2"}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N,
     description: "paper Table 2"}
design:
  type: sobol
  # N = 64: 512 runs fit 10 min on 2 cores (docs/sensitivity.md); a power of two keeps the
  # Sobol' points balanced
  options: {base_samples: 64, second_order: false}
  seed: 1
responses: [total.std_N, total.stat_min_N]
analysis:
  models: [sobol]
execution:
  backend: local
  workers: 2
  timeout_s: 600
