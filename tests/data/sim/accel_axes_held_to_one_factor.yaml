# tools/any_rig/promise_audit.py --seed 60, recording 14: an accelerometer 3.7 % low on average but
# 0.963 / 0.953 / 0.974 per axis, strong motion (gain 0.93), 100 Hz IMU, free scale. Auto estimates one
# factor for all axes (sim_recovery_test.cpp AccelerometerAxesHeldToOneFactorCarryTheirCost).
preset: full
seed: 1014
duration_s: 120
imu:
  rate_hz: 100
  gyro_noise_density_radps_sqrthz: 0.000126304
  accel_noise_density_mps2_sqrthz: 0.00164103
  gyro_bias_radps: [0.000950759, -0.00897004, 0.00372091]
  accel_bias_mps2: [-0.0629048, -0.0782739, 0.0474609]
  accel_matrix: [0.962784, 0.952656, 0.974298]
  gyro_matrix: [1, 1, 1]
camera:
  rate_hz: 15
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: -0.0257388
  clock_offset_s: -1.42251
  clock_drift_ppm: 4.25089
  rotation_noise_deg: 0.0765703
  position_noise_m: 0.00516723
  position_noise_correlation_s: 0
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [-0.907046, -2.1186, -2.07816]
  p_traj_world_m: [-1.12152, 2.67502, 0]
  scale: 1.01719
motion:
  rotation_terms:
    - {amplitude_rad: [0.558175, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.465146, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.837263], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.232573, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.232573, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.279088], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.744234, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.558175, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.279088], frequency_hz: 0.264575131, phase_rad: 2.1}
