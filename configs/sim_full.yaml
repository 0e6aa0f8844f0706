# camimu simulate config: preset `full`, a handheld EuRoC-like sequence.
#   camimu simulate --config configs/sim_full.yaml --output-dir /tmp/sim
# Every key except `preset` and `duration_s` is optional; omitted keys keep the preset's value.
# Units are in the key names. Conventions: T_a_b maps frame b into frame a; a camera pose stamped
# t_cam describes the IMU instant t_cam + clock_offset_s + time_offset_s; metric = scale * units.
preset: full            # full | planar | yaw-only | single-axis | constant-rate | still
seed: 1                 # same seed, same dataset
duration_s: 60
gravity_mps2: 9.81      # world gravity is [0, 0, -gravity_mps2]

imu:
  rate_hz: 200
  start_ns: 1400000000000000000            # first IMU stamp (epoch-like)
  gyro_noise_density_radps_sqrthz: 1.6968e-4   # discrete sigma = density * sqrt(rate_hz)
  accel_noise_density_mps2_sqrthz: 2.0e-3
  gyro_random_walk_radps2_sqrthz: 0.0          # EuRoC: 1.9393e-5 (0 = constant bias)
  accel_random_walk_mps3_sqrthz: 0.0           # EuRoC: 3.0e-3
  gyro_bias_radps: [0.0012, -0.0021, 0.0008]
  accel_bias_mps2: [0.02, -0.015, 0.03]
  gyro_saturation_radps: 0                     # per-axis clip, 0 = off
  accel_saturation_mps2: 0
  gaps: []                                     # e.g. [{start_s: 20, duration_s: 0.5}]

camera:
  rate_hz: 20
  margin_s: 0.5             # camera covers the IMU span minus this on both ends
  # Truth extrinsic T_imu_cam (EuRoC cam0 T_BS); q_imu_cam_xyzw + p_imu_cam_m also work.
  T_imu_cam:
    - [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975]
    - [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768]
    - [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949]
    - [0.0, 0.0, 0.0, 1.0]
  time_offset_s: 0.012      # t_imu = t_cam + clock_offset_s + time_offset_s
  clock_offset_s: 0.0       # coarse clock-base shift (e.g. 1.4e9: camera clock from 0, IMU from epoch)
  rotation_noise_deg: 0.02  # per-axis sigma, right-multiplied Exp(noise)
  position_noise_m: 0.001
  outlier_fraction: 0.0     # fraction of poses given a jump of the sizes below
  outlier_rotation_deg: 10
  outlier_position_m: 0.5
  drop_fraction: 0.0        # fraction of frames dropped at random

trajectory_world:           # p_traj = (R_traj_world p_world + p_traj_world_m) / scale
  rotation_rad: [0.0, 0.0, 0.7]   # R_traj_world = Exp(rotation_rad)
  p_traj_world_m: [1.0, -2.0, 0.0]
  scale: 1.0                # metric = scale * trajectory units; != 1 writes `scale: free`

# The preset's motion (shown here for reference; edit to taste). phi(t) = offset + rate*t +
# sum amplitude*sin(2 pi f t + phase), R_world_imu = Exp(phi); p(t) = offset + sum(...).
motion:
  rotation_offset_rad: [0.1, -0.2, 0.5]
  rotation_terms:
    - {amplitude_rad: [0.6, 0, 0], frequency_hz: 0.282842712, phase_rad: 0.3}
    - {amplitude_rad: [0, 0.5, 0], frequency_hz: 0.346410162, phase_rad: 1.1}
    - {amplitude_rad: [0, 0, 0.9], frequency_hz: 0.447213595, phase_rad: 2.0}
    - {amplitude_rad: [0.25, 0, 0], frequency_hz: 0.663324958, phase_rad: 0.7}
    - {amplitude_rad: [0, 0.25, 0], frequency_hz: 0.721110255, phase_rad: 1.9}
    - {amplitude_rad: [0, 0, 0.3], frequency_hz: 0.529150262, phase_rad: 0.4}
  position_offset_m: [0, 0, 1.2]
  position_terms:
    - {amplitude_m: [0.8, 0, 0], frequency_hz: 0.173205081, phase_rad: 0.0}
    - {amplitude_m: [0.2, 0, 0], frequency_hz: 0.412310563, phase_rad: 1.3}
    - {amplitude_m: [0, 0.7, 0], frequency_hz: 0.223606798, phase_rad: 0.5}
    - {amplitude_m: [0, 0.15, 0], frequency_hz: 0.435889894, phase_rad: 2.1}
    - {amplitude_m: [0, 0, 0.4], frequency_hz: 0.264575131, phase_rad: 1.0}
    - {amplitude_m: [0, 0, 0.1], frequency_hz: 0.479583152, phase_rad: 0.2}
