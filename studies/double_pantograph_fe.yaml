# Two WBL88 pantographs 200 m apart on the FE EN 50318 reference line (larsson_drugge_table1_fe):
# the trailing pantograph runs in the waves the leading one leaves — a case the paper's lumped
# catenary cannot represent. Three head-suspension states (as wear_states_fig9), three speeds.
name: double_pantograph_fe
description: >
  Leading (p1) and trailing (p2) pantograph 200 m apart, C/F at the Table 2 minimum, Table 1
  and the Table 2 maximum, 200–300 km/h; each pantograph's statistics while its own head is
  in the two middle spans of a 12-span line.
model:
  parameter_set: larsson_drugge_table1_fe
run:
  speeds_kmh: [200, 250, 300]
  n_spans: 12               # 12 x 60 m: the trailing head (200 m behind) crosses spans 5-7 before the leading one reaches the far anchor
  eval_spans: [5, 7]
  trailing_pantographs_m: [200.0]   # assumed: a stated distance of the order of two coupled units
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, unit: Ns/m}
  - {name: F, path: head_suspension.friction_N, unit: N}
design:
  type: cases
  options:
    cases:
      - {name: table2_min, values: {C: 1.0, F: 0.1}}
      - {name: table1, values: {C: 2.6, F: 0.15}}
      - {name: table2_max, values: {C: 10.0, F: 1.0}}
responses: [p1_front.std_N, p1_rear.std_N, p2_front.std_N, p2_rear.std_N, p1_front.mean_N, p2_front.mean_N, p1_front.min_N, p2_front.min_N]
execution:
  backend: local
  timeout_s: 1200
