kind: free_decay
data: ../measurements/free_decay_friction.csv
rig:
  mass_kg: 0.8
  static_load_N: 50.0
  initial_compression_m: 0.038
suspension:
  preload_N: 10.0
  stiffness_N_per_m: 1000.0
  end_stop_distance_m: 0.0335
  end_stop_stiffness_N_per_m: 7550.0
  viscous_damping_Ns_per_m: 2.6
  friction_N: 0.0
sensor:
  bias_fraction: 0.005
  drift_fraction: 0.005
