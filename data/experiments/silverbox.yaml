# Silverbox benchmark (Wigren & Schoukens 2013): an electronic forced Duffing oscillator,
# m·ÿ + d·ẏ + k(y)·y = u, input u and output y measured in volts at 610.35 Hz.
# Data, provenance and licence: ../measurements/README.md (silverbox_snls80mv).
# Split as the benchmark's loaders use it (0-based sample indices of SNLS80mV): estimation on
# the multisine part [40650, 127400), the held-out test on the "arrow" part [100, 40575)
# (growing amplitude: it reaches beyond the estimation block's amplitudes).
kind: driven
description: Silverbox (Wigren & Schoukens 2013), base model linear
# output_error: the record has ~10 samples per period of the resonance (~60 Hz at
# 610 Hz), too coarse for differentiating the measured output (inverse_dynamics' bias)
method: output_error
# the input between samples: band-limited, output_error's default on a coarse record (3.1
# samples per period of the input's 99 % bandwidth, 196 Hz); measured on the estimation block,
# 99.99 % of the input's power lies below 200 Hz = 0.66 of Nyquist, inside the
# reconstruction's pass band (0.80, discrepancy/resample.py). `input_interpolation: linear`
# gives the earlier linear hold.
data: ../measurements/silverbox_snls80mv.csv.gz
rows: [40650, 127400]
validate: {data: ../measurements/silverbox_snls80mv.csv.gz, rows: [100, 40575]}
columns: {time_s: time_s, force_N: input_V, position_m: output_V}
units: {force_N: V, position_m: V}
# linear base model; the values are only starting values (refitted: the paper gives the
# structure, not the parameters); the units are V·s²/V, V/V and V·s/V
system:
  mass_kg: 1.0e-5
  stiffness_N_per_m: 1.0
  viscous_damping_Ns_per_m: 2.0e-4
  friction_N: 0.0
refit: [mass_kg, stiffness_N_per_m, viscous_damping_Ns_per_m]
# assumed: the input channel's offset within 2 % of its range, no drift declared
sensor: {bias_fraction: 0.02, drift_fraction: 0.0}
