# Screening: 8 pantograph and catenary factors in 16 runs, a 2^(8−4) fractional factorial of
# resolution IV (main effects clear of two-factor interactions), at 220 km/h.
# Ranges: C, K, F, S from Larsson & Drugge Table 2. The others are not given by the paper and are
# assumed, each around its Table 1 / parameter-set value:
#   C_F  frame damping 45–80 Ns/m       (assumed: ±30 % around Table 1's 63.5 Ns/m)
#   P    suspension preload 5–15 N      (assumed: 10 N ± 50 %; data/model_assumptions.md: K's sign needs P ≈ 5–20 N)
#   m_c  catenary mass 20–30 kg         (assumed: ±20 % around Table 1's 25 kg)
#   C_c  catenary damping 2–10 Ns/m     (assumed: 0.4–2 × Table 1's 5 Ns/m)
name: screening_fractional
description: >
  Which of eight pantograph and catenary parameters matter at 220 km/h? 2^(8−4) resolution IV.
model:
  parameter_set: larsson_drugge_table1
run:
  speed_kmh: 220
  n_spans: 12
  eval_spans: [5, 7]
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: K, path: head_suspension.stiffness_N_per_m, low: 950.0, high: 1250.0, unit: N/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
  - {name: S, path: head_suspension.end_stop_distance_m, low: 0.03, high: 0.04, unit: m}
  - {name: C_F, path: frame.frame_damping_Ns_per_m, low: 45.0, high: 80.0, unit: Ns/m}
  - {name: P, path: head_suspension.preload_N, low: 5.0, high: 15.0, unit: N}
  - {name: m_c, path: catenary.mass_kg, low: 20.0, high: 30.0, unit: kg}
  - {name: C_c, path: catenary.damping_Ns_per_m, low: 2.0, high: 10.0, unit: Ns/m}
design:
  type: fractional_factorial
  options: {resolution: 4}      # minimum-aberration generators from the standard tables
  seed: 8
responses: [sum_std_N, total.stat_min_N]
analysis:
  models: [effects, anova]
  pooling: {rule: lenth}        # 15 contrasts, no replicates: pool what Lenth's ME calls inactive
execution:
  backend: local
  timeout_s: 600
