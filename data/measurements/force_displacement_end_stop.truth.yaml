scenario:
  kind: force_displacement
  effects:
  - end_stop
  out_of_library: null
  coloured_noise: false
  seed: 5003
hidden:
  effects:
  - end_stop
  values:
    end_stop_distance_m: 0.033935921777182826
    end_stop_stiffness_N_per_m: 5647.4136157196535
  noise:
    white_fraction: 0.003
    bias: 0.42279947065290985
    drift: -0.11798112153721801
    coloured: false
generator: panto_doe.model.rig (Exudyn), v_reg = 2e-05 m/s
