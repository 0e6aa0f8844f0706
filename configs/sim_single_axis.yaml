# camimu simulate config: preset `single-axis`: rotation about one fixed body axis (here tilted
# 45 deg from gravity), plus handheld translation. The extrinsic rotation about that axis and
# p_imu_cam along it are not observable (docs/math.md §5).
# All keys of configs/sim_full.yaml are accepted; omitted keys keep the preset's values.
preset: single-axis
seed: 1
duration_s: 60
camera:
  time_offset_s: 0.01
motion:
  axis: [1, 0, 1]   # body axis (normalised); rotation terms are re-aimed along it, norms kept
  rotation_terms:
    - {amplitude_rad: [0.8, 0, 0], frequency_hz: 0.346410162, phase_rad: 0.2}
    - {amplitude_rad: [0.3, 0, 0], frequency_hz: 0.663324958, phase_rad: 1.4}
