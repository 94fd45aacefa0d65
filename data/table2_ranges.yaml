# Larsson & Drugge Table 2: range of head-assembly subsystem parameters (new, used and worn pantographs).
source: "Larsson & Drugge Table 2 (Larsson & Drugge, Dynamic behaviour of pantographs due to different wear situations)"
factors:
  C: {path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  K: {path: head_suspension.stiffness_N_per_m, low: 950.0, high: 1250.0, unit: N/m}
  F: {path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
  S: {path: head_suspension.end_stop_distance_m, low: 0.03, high: 0.04, unit: m}
