# tools/any_rig/promise_audit.py --hard --seed 65, recording 36: weak motion (gain 0.12, about 0.11 m/s^2),
# 0.63 deg of orientation noise per pose, free scale, 10 Hz poses. Gravity rotated by the noisy
# orientations swamps the motion; the scale came out 21 % high at 4.4 sigma, status ok
# (sim_recovery_test.cpp OrientationNoiseAgainstWeakMotionCarriesTheScaleBias).
preset: full
seed: 1036
duration_s: 30
imu:
  rate_hz: 100
  gyro_noise_density_radps_sqrthz: 0.000393694
  accel_noise_density_mps2_sqrthz: 0.00370311
  gyro_bias_radps: [-0.00370732, 0.000980734, -0.00364062]
  accel_bias_mps2: [-0.0583316, 0.0412859, 0.00552104]
  accel_matrix: [0.966677, 0.966677, 0.966677]
  gyro_matrix: [1.01325, 0.995664, 1.01012]
camera:
  rate_hz: 10
  T_imu_cam: [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
  time_offset_s: 0.0157365
  clock_offset_s: 0
  clock_drift_ppm: 47.5242
  rotation_noise_deg: 0.626065
  position_noise_m: 0.00167731
  position_noise_correlation_s: 0.678462
  outlier_fraction: 0
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: 0
trajectory_world:
  rotation_rad: [-0.082144, 1.67626, 1.4079]
  p_traj_world_m: [-4.93455, 0.978039, 0]
  scale: 0.0934788
motion:
  rotation_terms:
    - {amplitude_rad: [0.072964, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.0608033, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.109446], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.0304017, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.0304017, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.036482], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_terms:
    - {amplitude_m: [0.0972853, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0, 0.072964, 0], frequency_hz: 0.223606798, phase_rad: 1.3}
    - {amplitude_m: [0, 0, 0.036482], frequency_hz: 0.264575131, phase_rad: 2.1}
