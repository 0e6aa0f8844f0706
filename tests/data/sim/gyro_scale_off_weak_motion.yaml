# tools/any_rig/promise_audit.py --gyro --seed 14, recording 009: a gyro 1-2 % off per axis (not estimated by auto),
# an accelerometer 2.4-4 % low, free scale (tests/pipeline/sim_recovery_test.cpp HeldGyroScaleCarriesItsCost).
preset: full
seed: 1009
duration_s: 60
imu:
  rate_hz: 100
  gyro_noise_density_radps_sqrthz: 0.000335197
  accel_noise_density_mps2_sqrthz: 0.00177935
  gyro_bias_radps: [-0.00838773, -0.00272717, 0.00972106]
  accel_bias_mps2: [-0.00460235, -0.0762147, 0.0540247]
  accel_matrix: [0.97377, 0.97377, 0.97377]
  gyro_matrix: [0.984573, 1.01398, 0.98905]
camera:
  rate_hz: 30
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: 0.00433397
  clock_offset_s: 0
  clock_drift_ppm: 0
  rotation_noise_deg: 0.239842
  position_noise_m: 0.00983298
  position_noise_correlation_s: 0
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [2.71012, 2.23204, 0.490895]
  p_traj_world_m: [-2.74125, 4.49979, 0]
  scale: 0.294956
motion:
  rotation_terms:
    - {amplitude_rad: [0.22733, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.189442, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.340996], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.094721, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.094721, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.113665], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.303107, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.22733, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.113665], frequency_hz: 0.264575131, phase_rad: 2.1}
