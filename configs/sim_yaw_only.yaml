# camimu simulate config: preset `yaw-only`: rotation only about world z (the gravity axis),
# with 3-D handheld translation. p_imu_cam along z is not observable (docs/math.md §5).
# All keys of configs/sim_full.yaml are accepted; omitted keys keep the preset's values.
preset: yaw-only
seed: 1
duration_s: 60
camera:
  time_offset_s: 0.01
motion:
  rotation_terms:
    - {amplitude_rad: [0, 0, 1.2], frequency_hz: 0.173205081, phase_rad: 0.4}
    - {amplitude_rad: [0, 0, 0.4], frequency_hz: 0.360555128, phase_rad: 1.7}
