# tools/any_rig/promise_audit.py --gyro --seed 70, recording 17: an accelerometer 2.7 % low (0.978 / 0.967 /
# 0.974), a gyro 1-1.6 % off per axis, free scale. It reads gravity 1.7 % low and auto takes the accelerometer as
# calibrated (sim_recovery_test.cpp AccelerometerTakenAsCalibratedWithAFreeScaleCarriesItsCost).
preset: full
seed: 1017
duration_s: 45
imu:
  rate_hz: 100
  gyro_noise_density_radps_sqrthz: 0.000223425
  accel_noise_density_mps2_sqrthz: 0.00400394
  gyro_bias_radps: [-0.00326633, 0.00131787, -0.00985171]
  accel_bias_mps2: [0.0620657, 0.0781032, 0.0715436]
  accel_matrix: [0.978393, 0.967453, 0.974131]
  gyro_matrix: [0.986966, 1.00847, 1.01609]
camera:
  rate_hz: 30
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: 0.0165726
  clock_offset_s: 0
  clock_drift_ppm: 37.6191
  rotation_noise_deg: 0.0763863
  position_noise_m: 0.00101523
  position_noise_correlation_s: 0
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [-2.95889, 0.767246, 2.10585]
  p_traj_world_m: [-4.56106, -2.06002, 0]
  scale: 0.148239
motion:
  rotation_terms:
    - {amplitude_rad: [0.301181, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.250984, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.451771], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.125492, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.125492, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.15059], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.401574, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.301181, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.15059], frequency_hz: 0.264575131, phase_rad: 2.1}
