# tools/any_rig/promise_audit.py --seed 34, recording 18: an accelerometer 3.6 % low that auto holds as inseparable from
# the bias while it reads gravity only 1.7 % low, free scale (tests/pipeline/sim_recovery_test.cpp HeldInseparableScaleCarriesItsCostWhateverTheReading).
preset: full
seed: 1018
duration_s: 120
imu:
  rate_hz: 400
  gyro_noise_density_radps_sqrthz: 0.000102594
  accel_noise_density_mps2_sqrthz: 0.00242588
  gyro_bias_radps: [-0.00792398, 0.00764836, 0.00251161]
  accel_bias_mps2: [-0.0739523, 0.0168477, 0.0652493]
  accel_matrix: [0.959193, 0.952187, 0.979654]
  gyro_matrix: [1, 1, 1]
camera:
  rate_hz: 10
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: 0.0394576
  clock_offset_s: 0
  clock_drift_ppm: 0
  rotation_noise_deg: 0.0831757
  position_noise_m: 0.00300902
  position_noise_correlation_s: 0.295629
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [0.269795, 0.448825, 2.1236]
  p_traj_world_m: [-3.03983, -2.35362, 0]
  scale: 0.350909
motion:
  rotation_terms:
    - {amplitude_rad: [0.229481, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.191234, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.344221], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.0956169, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.0956169, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.11474], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.305974, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.229481, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.11474], frequency_hz: 0.264575131, phase_rad: 2.1}
