# Phone D1 of Mustaniemi et al., "Inertial-based scale estimation for structure from motion on
# mobile devices" (IROS 2017), as copied to ../shared/data/phone/D1: the phone's raw files, read as
# they are (docs/formats.md, "A phone").
#   camimu calibrate --config configs/examples/phone_D1.yaml -o out_phone_D1
# The paths resolve against this file's folder.
imu:
  # Two files, t[ns] x y z, space-separated, rad/s and m/s^2 (Android SensorManager layout).
  gyro: {path: ../../../shared/data/phone/D1/gyroscope.txt, delimiter: space, time_unit: ns, unit: radps}
  accel: {path: ../../../shared/data/phone/D1/accelerometer.txt, delimiter: space, time_unit: ns, unit: mps2}
trajectory:
  # Monocular structure from motion, 30 Hz: t[ns] x y z qw qx qy qz, where the quaternion is
  # R_cam_world (world to camera) and x y z is the camera centre in the world.
  path: ../../../shared/data/phone/D1/poses.txt
  format: generic
  delimiter: space
  time_unit: ns
  columns: {t: 0, position: [1, 2, 3], quaternion_wxyz: [4, 5, 6, 7]}
  rotation: R_cam_world
  position: camera_centre
# SfM has no metric scale: estimate it (metric = scale x SfM units).
scale: free
