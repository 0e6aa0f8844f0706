imu:
  path: imu.csv
  format: generic
  delimiter: tab
  columns: {t: 0, gyro: [1, 2, -.INF], accel: [4, 5, 6]}
  time_unit: us
  gyro_unit: degps
  accel_unit: g
  max_gap_periods: 4
  gyro_noise_density_radps_sqrthz: 1.7e-4
trajectory:
  path: /abs/traj.csv
  format: generic
  delimiter: ","
  columns: {t: 0, position: [1, 2, 3], quaternion_xyzw: [5, 6, 7, 4]}
  time_unit: ns
  poses: T_cam_world
  rotation_noise_deg: 0.5
  position_noise_m: 0.01
estimate: rotation-only
scale: free
time_offset: {search_window_s: 0.5, initial_s: 0.01, fixed: false, detect_clock_offset: true}
extrinsic:
  initial_T_imu_cam: [[1, 0, 0, 0.1], [0, 1, 0, 0], [0, 6, 1, 0], [0, 0, 0, 1]]
  fix_rotation: true
  fix_translation: false
gyro_bias: {initial_radps: [0.01, 0, -0.01], fixed: true}
accel_bias: {gyro_unitinitial_mps2: [0, 0, 0], fixed: false}
gravity: {norm_mps2: 9.81, fixed: true}
solver: {loss: 0.0001}
gates: {max_rotation_residual_deg: 1, max_sigma_rotation_deg: 0.5, max_sigma_time_offset_s: 0.001, max_sigma_translation_m: 0.01}
expect: {time_offset_s: 0.0, tolerance_deg: 0.1, tos: 0.002}
outputs: {export: [kaobsr, json], report: false, residuals_csv: true}
allow_degenerate: true
