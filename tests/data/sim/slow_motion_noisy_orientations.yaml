# tools/any_rig/promise_audit.py --hard --metric --seed 5, recording 9: 0.61 deg of orientation noise per pose
# at 30 Hz on slow motion (gain 0.19), metric positions with 1.7 mm of noise correlated over 0.58 s.
# The 1-pose rows' lever-arm regressor is noise (sim_recovery_test.cpp SlowMotionNoisyOrientationsChooseLongRows).
preset: full
seed: 1009
duration_s: 45
imu:
  rate_hz: 200
  gyro_noise_density_radps_sqrthz: 0.000200969
  accel_noise_density_mps2_sqrthz: 0.00282245
  gyro_bias_radps: [0.00833146, 0.00775881, 0.000911846]
  accel_bias_mps2: [-0.0970879, 0.0556765, -0.0144537]
  accel_matrix: [0.964239, 0.969346, 0.968116]
  gyro_matrix: [1.00974, 0.984727, 1.01042]
camera:
  rate_hz: 30
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: 0.0245017
  clock_offset_s: 0.334979
  clock_drift_ppm: 13.6286
  rotation_noise_deg: 0.611264
  position_noise_m: 0.00169215
  position_noise_correlation_s: 0.576881
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [0.453851, 1.24909, 0.793412]
  p_traj_world_m: [-0.181209, 4.11715, 0]
  scale: 1
motion:
  rotation_terms:
    - {amplitude_rad: [0.112774, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.0939782, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.169161], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.0469891, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.0469891, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.0563869], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.150365, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.112774, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.0563869], frequency_hz: 0.264575131, phase_rad: 2.1}
