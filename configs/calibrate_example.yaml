# camimu calibrate: every key, with its default. Paths are relative to this file's folder.
# Unknown keys are an error (file:line), so a typo never goes unnoticed.
# Command-line options override these values.
imu:
  path: ../data/imu0.csv
  format: euroc                # euroc | kalibr | generic | rostopic-csv | ros2-csv
  # generic only: delimiter (',', 'tab', 'space'), 0-based columns and units
  # delimiter: ","
  # columns: {t: 0, gyro: [1, 2, 3], accel: [4, 5, 6]}
  time_unit: ns                # s | ms | us | ns
  gyro_unit: radps             # radps | degps
  accel_unit: mps2             # mps2 | g
  gyro_noise_density_radps_sqrthz: 1.6968e-4   # datasheet white noise (weights step 1)
  accel_noise_density_mps2_sqrthz: 2.0e-3
  max_gap_periods: 5           # a sample step longer than this x the median period is a gap
  # An IMU in two files (phone logs, t x y z), instead of path: the accelerometer is interpolated
  # to the gyro's stamps (docs/formats.md, "An IMU in two files").
  # gyro:  {path: gyroscope.txt, delimiter: space, time_unit: ns, unit: radps, columns: {t: 0, xyz: [1, 2, 3]}}
  # accel: {path: accelerometer.txt, delimiter: space, time_unit: ns, unit: mps2}
trajectory:
  path: ../data/cam0_vio_openvins.tum
  format: tum                  # tum | euroc-csv | euroc-vicon | euroc-groundtruth | orbslam3 |
                               # orbslam3-euroc-gt | openvins | vins-fusion | hand-eye-csv | generic |
                               # rostopic-csv | ros2-csv
  poses: T_world_cam           # T_world_cam | T_cam_world (the file stores the inverse)
  # Or part by part (SfM files often mix them; docs/formats.md, "What a pose's parts mean"):
  # rotation: R_world_cam      # R_world_cam (camera to world) | R_cam_world (world to camera)
  # position: camera_centre    # camera_centre (= p_world_cam) | t_cam_world (= p_cam_world)
  # generic only:
  # delimiter: space
  # columns: {t: 0, position: [1, 2, 3], quaternion_xyzw: [4, 5, 6, 7]}   # or quaternion_wxyz: [...]
  # time_unit: s
  rotation_noise_deg: 0.05     # per pose; only its ratio to the IMU noise matters (rescaled from the residuals)
  position_noise_m: 0.0002     # per pose, metric; likewise relative to the accel weighting noise
estimate: full                 # full | rotation-only
scale: fixed                   # fixed (metric: mocap, VIO, stereo) | free (monocular SLAM)
time_offset:
  search_window_s: 1.0         # +- around 0 for the coarse cross-correlation
  # initial_s: 0.0             # start from this offset instead of the correlation peak
  fixed: false
  detect_clock_offset: true    # search the whole span when the stamps do not overlap
extrinsic:
  # initial_T_imu_cam: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]   # also the prior for held directions
  fix_rotation: false
  fix_translation: false
gyro_bias: {fixed: false}      # initial_radps: [0, 0, 0]
accel_bias: {fixed: false}     # initial_mps2: [0, 0, 0]
gravity: {norm_mps2: 9.81, fixed: false}
solver:
  loss: huber                  # huber | cauchy | none
  loss_scale: 3.0              # in sigmas (3-component residuals; scaled by sqrt(k/3) for k components)
  max_iterations: 100
  max_relinearisations: 6
  threads: 2                   # camimu's own loops (identical results for any count; Ceres runs single-threaded)
  accel_weight_noise_density_mps2_sqrthz: 0.03   # effective accel noise for step-2 weights
  joint_refinement: true       # final solve of every parameter together
  init_window_s: 0.5           # window for the closed-form rotation initialisation
  step2_interval_s: auto       # step-2 rows: auto (chosen from the data), 0 (consecutive poses) or seconds
observability:
  weak_below: 0.01             # normalised score thresholds (see docs/observability.md)
  unobservable_below: 0.0001
  single_axis_snr_below: 3     # one rotation axis and no sideways acceleration: see docs/observability.md
  # held_prior_sigma: {translation_m: 0.05, time_offset_s: 0.02, accel_bias_mps2: 0.2, gyro_bias_radps: 0.01, rotation_deg: 10}
# gates: {max_rotation_residual_deg: 0.1, max_sigma_rotation_deg: 0.05, max_sigma_time_offset_s: 0.001}
# expect: {T_imu_cam: [[...4x4...]], time_offset_s: 0, tolerance_deg: 0.1, tolerance_m: 0.01, tolerance_s: 0.002}
outputs:
  export: []                   # kalibr | openvins | vins-fusion | basalt | orbslam3 | json
  report: true
  residuals_csv: true
allow_degenerate: false
