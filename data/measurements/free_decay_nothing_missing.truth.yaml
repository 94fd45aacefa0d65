scenario:
  kind: free_decay
  effects: []
  out_of_library: null
  coloured_noise: false
  seed: 5002
hidden:
  effects: []
  values: {}
  noise:
    white_fraction: 0.003
    bias: -4.432118413129885e-06
    drift: 2.4390645351821185e-05
    coloured: false
generator: panto_doe.model.rig (Exudyn), v_reg = 2e-05 m/s
