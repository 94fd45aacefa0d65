kind: line_test
model:
  parameter_set: larsson_drugge_table1_fe_modal
  overrides: {}
runs:
- data: ../measurements/line_test_fe_head_friction_200kmh.csv
  speed_kmh: 200.0
- data: ../measurements/line_test_fe_head_friction_250kmh.csv
  speed_kmh: 250.0
conditions:
  n_spans: 4
  eval_spans:
  - 1
  - 3
sensor:
  bias_fraction: 0.005
  drift_fraction: 0.005
