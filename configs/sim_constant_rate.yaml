# camimu simulate config: preset `constant-rate`: a constant angular velocity vector (phi = w t),
# so every gyro interval is identical and time_offset_s is unobservable (docs/math.md §5). No
# translation by default; add motion.position_terms for some.
# All keys of configs/sim_full.yaml are accepted; omitted keys keep the preset's values.
preset: constant-rate
seed: 1
duration_s: 30
camera:
  time_offset_s: 0.01
motion:
  rotation_rate_radps: [0.3, -0.4, 0.8]
  position_offset_m: [0, 0, 1.2]
