# tools/any_rig/promise_audit.py --hard --metric --seed 95, recording 37: an accelerometer 4.6 / 2.6 / 2.6 % low that
# reads gravity 1.7 % low, metric poses, weak motion (0.18 of configs/sim_full.yaml's), 60 s at 400 Hz / 30 Hz. Auto
# takes the factor as calibrated (common step 1.6 % at 2.7 sigma) (sim_recovery_test.cpp
# AccelerometerTakenAsCalibratedWithMetricPosesCarriesTheReading).
preset: full
seed: 1037
duration_s: 60
imu:
  rate_hz: 400
  gyro_noise_density_radps_sqrthz: 0.00042332
  accel_noise_density_mps2_sqrthz: 0.00345703
  gyro_bias_radps: [-0.00690105, 0.00042439, -0.00867562]
  accel_bias_mps2: [0.0764245, 0.0662776, 0.0768976]
  accel_matrix: [0.954086, 0.973948, 0.973783]
  gyro_matrix: [0.984492, 0.98446, 0.986304]
camera:
  rate_hz: 30
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: 0.0475886
  clock_offset_s: 0
  clock_drift_ppm: 0
  rotation_noise_deg: 0.145025
  position_noise_m: 0.0111177
  position_noise_correlation_s: 0.793633
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [-0.412718, -2.12278, 2.93271]
  p_traj_world_m: [1.84816, -2.08058, 0]
  scale: 1
motion:
  rotation_terms:
    - {amplitude_rad: [0.107743, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.0897856, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.161614], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.0448928, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.0448928, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.0538713], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.143657, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.107743, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.0538713], frequency_hz: 0.264575131, phase_rad: 2.1}
