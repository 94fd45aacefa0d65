current_driven_inverse_dynamics.csv: python scripts/score_tables.py run --tables driven_inverse_dynamics
current_driven_output_error_50Hz.csv: python scripts/score_tables.py run --tables
  driven_output_error_50Hz
current_line_test_fe_reduced.csv: python scripts/score_tables.py run --tables line_test_fe_reduced
current_rig_force_displacement.csv: python scripts/score_tables.py run --tables rig_force_displacement
current_rig_free_decay.csv: python scripts/score_tables.py run --tables rig_free_decay
  --seeds 1
current_sensor_free_decay.csv: python scripts/score_tables.py run --tables sensor_free_decay
  --seeds 3
fresh_driven_inverse_dynamics.csv: python scripts/score_tables.py run --tables driven_inverse_dynamics
  --fresh --seeds 2 --controls 4
fresh_driven_output_error_500Hz.csv: python scripts/score_tables.py run --tables driven_output_error_500Hz
  --fresh --seeds 1 --controls 2
fresh_rig_force_displacement.csv: python scripts/score_tables.py run --tables rig_force_displacement
  --fresh --seeds 2
fresh_rig_free_decay.csv: python scripts/score_tables.py run --tables rig_free_decay
  --fresh --seeds 1
