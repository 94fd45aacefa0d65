scenario:
  kind: free_decay
  effects:
  - friction
  out_of_library: null
  coloured_noise: false
  seed: 5001
hidden:
  effects:
  - friction
  values:
    friction_N: 0.3083634404022309
  noise:
    white_fraction: 0.003
    bias: 2.4213695911239693e-05
    drift: -3.875714617700378e-05
    coloured: false
generator: panto_doe.model.rig (Exudyn), v_reg = 2e-05 m/s
