# tools/any_rig/promise_audit.py --seed 8 --glitches, recording 0, without its glitch poses (outlier_fraction 0):
# an accelerometer 2.9-4.6 % low per axis that auto holds as "inseparable" (tests/pipeline/sim_recovery_test.cpp).
preset: full
seed: 1000
duration_s: 120
imu:
  rate_hz: 200
  gyro_noise_density_radps_sqrthz: 0.000193673
  accel_noise_density_mps2_sqrthz: 0.00107997
  gyro_bias_radps: [-0.00466465, -0.00184672, 0.00804129]
  accel_bias_mps2: [-0.0241849, -0.0772538, -0.0483287]
  accel_matrix: [0.95379, 0.971145, 0.952556]
  gyro_matrix: [1, 1, 1]
camera:
  rate_hz: 30
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: -0.0307769
  clock_offset_s: 0
  clock_drift_ppm: 0
  rotation_noise_deg: 0.340682
  position_noise_m: 0.00180609
  position_noise_correlation_s: 0.51322
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0.05
trajectory_world:
  rotation_rad: [2.94961, -2.62147, 0.721008]
  p_traj_world_m: [-1.22795, 1.60843, 0]
  scale: 0.131402
motion:
  rotation_terms:
    - {amplitude_rad: [0.252018, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.210015, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.378026], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.105007, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.105007, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.126009], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.336024, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.252018, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.126009], frequency_hz: 0.264575131, phase_rad: 2.1}
