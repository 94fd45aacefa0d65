# The paper's 2^4 (Table 2: C, K, F, S) at 220 km/h — the blind test on a validated line:
# the WBL88 pantograph of larsson_drugge_table1 unchanged, on the finite-element EN 50318
# reference catenary (larsson_drugge_table1_fe). Nothing is fitted to Table 3 here.
name: larsson_drugge_table3_fe
description: >
  2^4 full factorial of the head-suspension parameters of Table 2 at 220 km/h on the FE
  catenary (EN 50318:2002 reference line, 10 spans of 60 m), response σ_front + σ_rear of the
  0–20 Hz contact force over the two middle spans.
reference: larsson_drugge_table3
model:
  parameter_set: larsson_drugge_table1_fe
run:
  speed_kmh: 220            # seed: "The factorial design study was performed for a speed of 220 km/h"
  n_spans: 10               # the EN 50318 reference line's span count
  eval_spans: [4, 6]        # the two middle spans, clear of both anchors
  lowpass_hz: 20            # the band of this study's recorded (blind) results; on the FE line the unfiltered force also carries the mesh's and the penalty contact's content above 20 Hz, which Larsson & Drugge's lumped line has not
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
responses: [sum_std_N, total.mean_N, total.std_N, uplift_at_support_max_mm]
analysis:
  models: [effects, anova]
  pooling: {rule: order, order: 3}   # pool the 3- and 4-factor interactions (5 df)
execution:
  backend: local
  timeout_s: 900
  retries: 1
