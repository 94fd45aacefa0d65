# Seed Figure 8: the Table 1 pantograph from 150 to 300 km/h in steps of 10 km/h.
# Mean contact force of both strips and its dynamic range F_m ± 3σ against speed; the report
# draws the EN 50367 target mean force and checks F_m − 3σ > 0 and σ ≤ 0.3 F_m per speed.
name: speed_sweep_fig8
description: >
  Table 1 configuration, 150–300 km/h in 10 km/h steps (Larsson & Drugge Figure 8): F_m and F_m ± 3σ.
model:
  parameter_set: larsson_drugge_table1
run:
  speed_sweep_kmh: {start_kmh: 150, stop_kmh: 300, step_kmh: 10}   # seed: "150 km/h to 300 km/h with an increment of 10 km/h"
  n_spans: 12
  eval_spans: [5, 7]
  lowpass_hz: 0             # Larsson & Drugge read the unfiltered contact force (eq. 1, Table 3, Figs. 8-9): so does this reproduction
design:
  type: speed_sweep
responses: [total.mean_N, total.std_N, total.stat_max_N, total.stat_min_N, sum_std_N]
execution:
  backend: local
  timeout_s: 600
