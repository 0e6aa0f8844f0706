# camimu batch manifest over the bundled sample (EuRoC V1_01 crop, OpenVINS VIO poses).
#   camimu batch configs/batch_sample.yaml --output-dir out/batch_sample --jobs 2
# Paths are relative to this file's folder. Expected exit code: 4 (the job 'impossible-gate'
# fails its gate on purpose; the combined code is the highest job exit code).
defaults:                      # any calibrate option (docs/config.md); a job overrides key by key
  imu:
    format: euroc
    gyro_noise_density_radps_sqrthz: 1.6968e-4   # EuRoC imu0 sensor.yaml
    accel_noise_density_mps2_sqrthz: 2.0e-3
  trajectory:
    format: tum
    poses: T_world_cam
  scale: fixed                 # OpenVINS is metric VIO
  outputs: {report: false}

jobs:
  # 1. The sample as is, checked against EuRoC's cam0 T_BS (= T_imu_cam) and a zero time offset.
  - name: sample-full
    imu: ../data/imu0.csv                       # shorthand for {path: ../data/imu0.csv}
    trajectory: ../data/cam0_vio_openvins.tum
    estimate: full
    expect:
      T_imu_cam:
        - [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975]
        - [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768]
        - [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949]
        - [0.0, 0.0, 0.0, 1.0]
      tolerance_deg: 0.1
      tolerance_m: 0.015
      time_offset_s: 0.0
      tolerance_s: 0.002

  # 2. Rotation and time offset only (step 1): no translation, no accelerometer.
  - name: sample-rotation-only
    imu: {path: ../data/imu0.csv}               # the full map works too
    trajectory: ../data/cam0_vio_openvins.tum
    estimate: rotation-only

  # 3. A gate no calibration can meet, to show exit code 4 in the summary.
  - name: impossible-gate
    imu: ../data/imu0.csv
    trajectory: ../data/cam0_vio_openvins.tum
    gates:
      max_sigma_rotation_deg: 1.0e-9
