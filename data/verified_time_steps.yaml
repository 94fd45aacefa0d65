description: 'The default solver step of a run is the coarsest candidate step whose
  statistics stay within 1 % of a run at a quarter of that step at every cell (lumped
  line: the WBL88 at Table 1 and the 16 corners of Table 2 at 220 and 300 km/h, F_m
  and σ of each strip and of their total; FE line: the EN 50318 reference at 250 and
  300 km/h with its 16 quantities, the uplift within 0.5 mm, and the WBL88 on it at
  220 and 300 km/h; the reduced FE line fe_modal on the same cells, its unfiltered row
  argued, not measured). A deviation''s share of its goal ≤ 1 means converged. The chaotic
  cell (C−K+F−S− at 300 km/h on the lumped line, data/model_assumptions.md) is shown
  but does not decide the step. Bands: the contact force filtered 0–20 Hz (the default),
  and unfiltered (lowpass_hz 0; Larsson & Drugge''s σ).'
command: python benchmarks/convergence_defaults.py --kind KIND --write
kinds:
  lumped:
    cells: 34
    filtered:
      time_step_s: 0.0005
      candidates:
      - time_step_s: 0.001
        worst_share_of_goal: 1.592
        worst_cell: C-K-F-S+ 220
        worst_quantity: total std_N
        chaotic_cells:
        - cell: C-K+F-S- 300
          share_of_goal: 6.804
      - time_step_s: 0.0005
        worst_share_of_goal: 0.843
        worst_cell: C-K+F-S+ 220
        worst_quantity: front std_N
        chaotic_cells:
        - cell: C-K+F-S- 300
          share_of_goal: 2.682
      - time_step_s: 0.00025
        worst_share_of_goal: 0.042
        worst_cell: C-K+F-S+ 220
        worst_quantity: total std_N
        chaotic_cells:
        - cell: C-K+F-S- 300
          share_of_goal: 7.831
    raw:
      time_step_s: 0.00025
      candidates:
      - time_step_s: 0.001
        worst_share_of_goal: 12.971
        worst_cell: C-K+F-S+ 220
        worst_quantity: front std_N
        chaotic_cells:
        - cell: C-K+F-S- 300
          share_of_goal: 12.93
      - time_step_s: 0.0005
        worst_share_of_goal: 10.806
        worst_cell: C-K+F-S+ 220
        worst_quantity: front std_N
        chaotic_cells:
        - cell: C-K+F-S- 300
          share_of_goal: 19.134
      - time_step_s: 0.00025
        worst_share_of_goal: 0.676
        worst_cell: C-K-F-S+ 220
        worst_quantity: rear std_N
        chaotic_cells:
        - cell: C-K+F-S- 300
          share_of_goal: 4.416
  fe:
    cells: 4
    filtered:
      time_step_s: 0.000125
      candidates:
      - time_step_s: 0.0005
        worst_share_of_goal: 3.26
        worst_cell: en50318_2002_reference 300
        worst_quantity: total stat_min_N
        chaotic_cells: []
      - time_step_s: 0.00025
        worst_share_of_goal: 1.425
        worst_cell: en50318_2002_reference 300
        worst_quantity: total stat_min_N
        chaotic_cells: []
      - time_step_s: 0.000125
        worst_share_of_goal: 0.323
        worst_cell: en50318_2002_reference 300
        worst_quantity: total stat_min_N
        chaotic_cells: []
    raw:
      time_step_s: 0.0005
      candidates:
      - time_step_s: 0.0005
        worst_share_of_goal: 0.244
        worst_cell: larsson_drugge_table1_fe 220
        worst_quantity: rear std_N
        chaotic_cells: []
      - time_step_s: 0.00025
        worst_share_of_goal: 0.049
        worst_cell: larsson_drugge_table1_fe 220
        worst_quantity: rear std_N
        chaotic_cells: []
      - time_step_s: 0.000125
        worst_share_of_goal: 0.018
        worst_cell: en50318_2002_reference 300
        worst_quantity: total mean_N
        chaotic_cells: []
  fe_modal:
    cells: 4
    filtered:
      time_step_s: 0.001
      candidates:
      - time_step_s: 0.001
        worst_share_of_goal: 0.657
        worst_cell: larsson_drugge_table1_fe 220
        worst_quantity: front std_N
        chaotic_cells: []
      - time_step_s: 0.0005
        worst_share_of_goal: 0.343
        worst_cell: larsson_drugge_table1_fe 220
        worst_quantity: front std_N
        chaotic_cells: []
      - time_step_s: 0.00025
        worst_share_of_goal: 0.176
        worst_cell: larsson_drugge_table1_fe 220
        worst_quantity: front std_N
        chaotic_cells: []
    raw:
      time_step_s: 0.0005
      candidates: []
      argument: 'every mode kept unfiltered: the fe line''s unfiltered step (not measured)'
