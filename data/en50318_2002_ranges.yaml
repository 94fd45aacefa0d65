# EN 50318:2002 acceptance ranges of the reference model's results (contact force 0-20 Hz,
# statistics over the evaluation spans). Transcribed from Table III of Wang, Liu, Mu, Huang,
# Wang, Gao, "An Extended Habedank's Equation-Based EMTP Model of Pantograph Arcing
# Considering Pantograph-Catenary Interactions and Train Speeds", IEEE Trans. Power Delivery
# (F_m, sigma, F_m +- 3 sigma, uplift and contact loss also in GitHub
# ChandraguptSharma07/faraway backend/sim/validate.py; actual max/min in Wang et al. only).
# See docs/en50318_reference_sources.md.
source: "EN 50318:2002 ranges as reproduced by Wang et al. (IEEE Trans. Power Delivery), Table III"
speeds_kmh: [250, 300]
quantities:
  mean_N: {unit: N, label: "F_m", 250: [110, 120], 300: [110, 120]}
  std_N: {unit: N, label: "sigma", 250: [26, 31], 300: [32, 40]}
  stat_max_N: {unit: N, label: "F_m + 3 sigma", 250: [190, 210], 300: [210, 230]}
  stat_min_N: {unit: N, label: "F_m - 3 sigma", 250: [20, 40], 300: [-5, 20]}
  max_N: {unit: N, label: "actual max", 250: [175, 210], 300: [190, 225]}
  min_N: {unit: N, label: "actual min", 250: [50, 75], 300: [30, 55]}
  uplift_at_support_max_mm: {unit: mm, label: "max uplift at support", 250: [48, 55], 300: [55, 65]}
  loss_percent: {unit: "%", label: "contact loss", 250: [0, 0], 300: [0, 0]}
