# camimu simulate config: preset `planar`, a ground vehicle. Yaw about world z plus x-y
# translation at constant height; no roll or pitch. p_imu_cam along z and the accel bias
# components that trade with gravity are not observable from this motion (docs/math.md §5).
# All keys of configs/sim_full.yaml are accepted; omitted keys keep the preset's values.
preset: planar
seed: 1
duration_s: 120
imu:
  rate_hz: 200
camera:
  rate_hz: 20
  time_offset_s: 0.01
# The preset's motion, editable:
motion:
  rotation_terms:   # yaw only: amplitude along z
    - {amplitude_rad: [0, 0, 1.2], frequency_hz: 0.173205081, phase_rad: 0.4}
    - {amplitude_rad: [0, 0, 0.4], frequency_hz: 0.360555128, phase_rad: 1.7}
  position_offset_m: [0, 0, 0.3]   # constant height
  position_terms:   # x-y only
    - {amplitude_m: [2.0, 0, 0], frequency_hz: 0.111803399, phase_rad: 0.0}
    - {amplitude_m: [0.5, 0, 0], frequency_hz: 0.264575131, phase_rad: 0.9}
    - {amplitude_m: [0, 1.5, 0], frequency_hz: 0.132287566, phase_rad: 1.2}
    - {amplitude_m: [0, 0.4, 0], frequency_hz: 0.331662479, phase_rad: 0.3}
