# tools/any_rig/promise_audit.py --gyro --seed 14, recording 045: a gyro 1-2 % off per axis (not estimated by auto),
# an accelerometer 2.4-4 % low, free scale (tests/pipeline/sim_recovery_test.cpp HeldGyroScaleCarriesItsCost).
preset: full
seed: 1045
duration_s: 45
imu:
  rate_hz: 100
  gyro_noise_density_radps_sqrthz: 0.000293857
  accel_noise_density_mps2_sqrthz: 0.00276665
  gyro_bias_radps: [0.0025223, -0.00734018, 0.00406939]
  accel_bias_mps2: [-0.0700397, 0.0934236, -0.0296409]
  accel_matrix: [0.959978, 0.959978, 0.959978]
  gyro_matrix: [1.00848, 0.987197, 1.00519]
camera:
  rate_hz: 10
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: 0.0168008
  clock_offset_s: 0
  clock_drift_ppm: 43.6146
  rotation_noise_deg: 0.137897
  position_noise_m: 0.00458548
  position_noise_correlation_s: 0.738577
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [1.51448, -2.72832, -0.528924]
  p_traj_world_m: [4.79208, 2.62099, 0]
  scale: 0.0390434
motion:
  rotation_terms:
    - {amplitude_rad: [0.58044, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.4837, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.870661], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.24185, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.24185, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.29022], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.773921, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.58044, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.29022], frequency_hz: 0.264575131, phase_rad: 2.1}
