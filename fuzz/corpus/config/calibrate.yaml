# camimu calibrate config for the bundled sample (used by `make demo`).
# Paths are relative to this file's folder.
imu:
  path: imu0.csv
  format: euroc
  gyro_noise_density_radps_sqrthz: 1.6968e-4   # EuRoC imu0 sensor.yaml
  accel_noise_density_mps2_sqrthz: 2.0e-3
trajectory:
  path: cam0_vio_openvins.tum
  format: tum          # t[s] tx ty tz qx qy qz qw, poses T_world_cam
  poses: T_world_cam
estimate: full
scale: fixed           # OpenVINS is metric VIO
