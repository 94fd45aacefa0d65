# Seed Figure 9: three head-suspension states over 150–300 km/h: C and F at the Table 2
# minimum, at Table 1, and at the Table 2 maximum; everything else as Table 1.
name: wear_states_fig9
description: >
  Contact-force dynamic range F_m ± 3σ against speed for C = 1 Ns/m, F = 0.1 N (Table 2
  minimum), C = 2.6 Ns/m, F = 0.15 N (Table 1) and C = 10 Ns/m, F = 1 N (Table 2 maximum).
model:
  parameter_set: larsson_drugge_table1
run:
  speed_sweep_kmh: {start_kmh: 150, stop_kmh: 300, step_kmh: 10}
  n_spans: 12
  eval_spans: [5, 7]
  lowpass_hz: 0             # Larsson & Drugge read the unfiltered contact force (eq. 1, Table 3, Figs. 8-9): so does this reproduction
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, unit: Ns/m}
  - {name: F, path: head_suspension.friction_N, unit: N}
design:
  type: cases
  options:
    cases:
      - {name: table2_min, values: {C: 1.0, F: 0.1}}    # Larsson & Drugge Fig. 9 dashed lines
      - {name: table1, values: {C: 2.6, F: 0.15}}       # Larsson & Drugge Fig. 9 solid lines
      - {name: table2_max, values: {C: 10.0, F: 1.0}}   # Larsson & Drugge Fig. 9 dash-dotted lines
responses: [total.mean_N, total.std_N, total.stat_max_N, total.stat_min_N, sum_std_N]
execution:
  backend: local
  timeout_s: 600
