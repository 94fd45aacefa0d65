# A quick check that a study runs end to end (CI runs it from an installed wheel): 2^2 in the
# two dominant factors of Table 3, C and F, on their Table 2 ranges, at 200 km/h over 5 spans
# with spans 2–3 evaluated (clear of the start-up and of the last span). 4 runs of a few
# seconds each; not a result — the paper's conditions are studies/larsson_drugge_table3.yaml.
name: quick_check
description: >
  Smoke test: 2^2 in C and F (Table 2 ranges) at 200 km/h, 5 spans, 4 short runs.
model:
  parameter_set: larsson_drugge_table1
run:
  speed_kmh: 200
  n_spans: 5
  eval_spans: [2, 4]
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
design:
  type: full_factorial_2level
  seed: 200
responses: [sum_std_N, total.mean_N]
analysis:
  models: [effects]
execution:
  backend: local
  workers: 2
  timeout_s: 300
  retries: 0
