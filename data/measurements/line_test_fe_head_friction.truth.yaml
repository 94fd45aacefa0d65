effects:
- head_friction
values:
  head_suspension.friction_N: 0.876042905899937
noise:
- speed_kmh: 200.0
  strip: front
  bias: -0.06102390886156621
  drift: -0.007323570161173443
- speed_kmh: 200.0
  strip: rear
  bias: 0.5762824972208742
  drift: -0.5419767490818355
- speed_kmh: 250.0
  strip: front
  bias: -0.314048036188066
  drift: -0.6113628757151506
- speed_kmh: 250.0
  strip: rear
  bias: -0.37450207210823794
  drift: -0.26054983097925893
seed: 5006
generator: panto_doe.model.simulate (full model) on larsson_drugge_table1_fe
