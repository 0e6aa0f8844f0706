# tools/any_rig/promise_audit.py --metric --seed 4, recording 19: an accelerometer 4.7 / 4.3 / 2.0 % low that
# reads gravity 1.5 % low, metric poses, 120 s at 100 Hz / 15 Hz. Auto holds the common factor (step 4.2 % at
# 30 sigma) as inseparable from the bias (sim_recovery_test.cpp AccelerometerHeldWithAMaterialStepCarriesItsCost).
preset: full
seed: 1019
duration_s: 120
imu:
  rate_hz: 100
  gyro_noise_density_radps_sqrthz: 0.000498099
  accel_noise_density_mps2_sqrthz: 0.00346937
  gyro_bias_radps: [-0.00298722, -0.00988297, 0.00395958]
  accel_bias_mps2: [-0.0105117, 0.0486634, 0.0845528]
  accel_matrix: [0.953356, 0.956735, 0.97988]
  gyro_matrix: [1, 1, 1]
camera:
  rate_hz: 15
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: 0.0300372
  clock_offset_s: 0
  clock_drift_ppm: 0
  rotation_noise_deg: 0.330758
  position_noise_m: 0.00247362
  position_noise_correlation_s: 0.367185
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [1.29767, -1.73116, -1.01696]
  p_traj_world_m: [0.976016, -4.45659, 0]
  scale: 1
motion:
  rotation_terms:
    - {amplitude_rad: [0.322662, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.268885, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.483993], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.134442, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.134442, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.161331], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.430216, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.322662, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.161331], frequency_hz: 0.264575131, phase_rad: 2.1}
