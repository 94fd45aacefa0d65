# The EN 50318:2002 quantities the reference model misses, each with its value as recorded
# by `panto-doe en50318 --out results/en50318` (contact force 0-20 Hz, at the step verified
# for that band on the FE line, docs/time_steps.md) and the reason in docs/validation.md
# ("Verdict per miss"). tests/model/test_en50318.py fails when another quantity leaves its
# range, when a miss comes inside (then update this file, docs/validation.md and the README
# together) and when a miss grows beyond its recorded size.
misses:
  - {speed_kmh: 250, quantity: std_N, value: 31.7}
  - {speed_kmh: 250, quantity: stat_min_N, value: 18.9}
  - {speed_kmh: 250, quantity: uplift_at_support_max_mm, value: 40.0}
  - {speed_kmh: 300, quantity: stat_max_N, value: 231.0}
  - {speed_kmh: 300, quantity: max_N, value: 236.4}
  - {speed_kmh: 300, quantity: uplift_at_support_max_mm, value: 44.1}
