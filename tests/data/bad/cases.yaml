# Bad-input corpus (docs/hardening.md), checked by tests/hardening/bad_input_test.cpp.
#
# Reader cases (kind imu | trajectory) run the reader in process on `file` (or on generated text,
# `generate:`); expect is one of
#   error:    {message: <substring of InputError::message()>, line: <1-based, 0 = none>, field: <name, "" = whole line>}
#   accepted: {count: <samples or poses>, warning: <substring of one warning; omitted = no warnings>}
# Calibrate cases (kind calibrate) run the camimu binary on companion files derived from the
# bundled sample (data/imu0.csv, data/cam0_vio_openvins.tum) by the named transform, and expect
#   exit: <code> (docs/design.md: 2 input error, 3 not trustworthy) and stderr: [substrings].
# A crash (signal, exit code > 128) always fails. A known bug is a case that expects the right
# behaviour: it fails until the bug is fixed (there is no skip).
cases:
  # ---- IMU reader (EuRoC layout unless `format` says otherwise) ----
  - {name: imu_truncated_last_line, kind: imu, format: euroc, file: imu_truncated_last_line.csv,
     expect: {error: {message: "expected 7 comma-separated fields, got 3; the last line is cut: truncated file?", line: 12, field: ""}}}
  # pandas' to_csv writes its row index as the first column unless index=False (issue 29).
  - {name: imu_pandas_index, kind: imu, format: euroc, file: imu_pandas_index.csv,
     expect: {error: {message: "expected 7 comma-separated fields, got 8; the first field (0) looks like a row number: a leading index column", line: 2, field: ""}}}
  # One sensor of a phone's split IMU (t x y z) given as the IMU (issue 29): name --gyro/--accel.
  - {name: imu_one_sensor_file, kind: imu, format: euroc, file: imu_one_sensor.txt,
     expect: {error: {message: "the line has 4 space-separated fields (t x y z): this is one sensor of an IMU split in two files; pass --gyro FILE --accel FILE", line: 1, field: ""}}}
  - {name: imu_crlf, kind: imu, format: euroc, file: imu_crlf.csv, expect: {accepted: {count: 10}}}
  - {name: imu_bom, kind: imu, format: euroc, file: imu_bom.csv, expect: {accepted: {count: 10}}}
  # The EuRoC layout is ',' only: a tab-separated line is one field.
  - {name: imu_tabs, kind: imu, format: euroc, file: imu_tabs.csv,
     expect: {error: {message: "expected 7 comma-separated fields, got 1; the line has 7 tab-separated fields: set imu.delimiter", line: 1, field: ""}}}
  # ... while a generic layout with delimiter tab reads it.
  - {name: imu_tabs_generic_tab, kind: imu, format: generic, delimiter: "\t", file: imu_tabs.csv,
     expect: {accepted: {count: 10}}}
  - {name: imu_trailing_delimiter, kind: imu, format: euroc, file: imu_trailing_delimiter.csv,
     expect: {accepted: {count: 10}}}
  - {name: imu_scientific, kind: imu, format: euroc, file: imu_scientific.csv, expect: {accepted: {count: 10}}}
  - {name: imu_comments_mid, kind: imu, format: euroc, file: imu_comments_mid.csv, expect: {accepted: {count: 10}}}
  - {name: imu_timestamp_2pow63, kind: imu, format: euroc, file: imu_timestamp_2pow63.csv,
     expect: {error: {message: "'9223372036854775808' ns is outside the int64 nanosecond range", line: 5, field: timestamp}}}
  # Negative stamps (a clock relative to some trigger) are accepted as long as they increase.
  - {name: imu_negative_time, kind: imu, format: euroc, file: imu_negative_time.csv, expect: {accepted: {count: 10}}}
  - {name: imu_time_backwards, kind: imu, format: euroc, file: imu_time_backwards.csv,
     expect: {error: {message: "timestamp goes backwards: 1403715288887142912 ns on line 8 is not after 1403715288892143104 ns on line 7",
                      line: 8, field: timestamp}}}
  - {name: imu_zero_gyro, kind: imu, format: euroc, file: imu_zero_gyro.csv, expect: {accepted: {count: 10}}}
  - {name: imu_degps_as_radps, kind: imu, format: euroc, file: imu_degps_as_radps.csv,
     expect: {accepted: {count: 12, warning: "looks like deg/s; set gyro_unit: degps"}}}
  # Gyro and accelerometer columns swapped, with an impact of 40 m/s^2 in the "gyro" (issue 29):
  # named as the swap, not as a gyro in deg/s (which the 40 rad/s suggested before).
  - {name: imu_gyro_accel_swapped, kind: imu, format: euroc, file: imu_gyro_accel_swapped.csv,
     expect: {accepted: {count: 11, warning: "the gyro reads gravity and the accelerometer does not: gyro and accelerometer swapped?"}}}
  - {name: imu_binary, kind: imu, format: euroc, file: imu_binary.bin,
     expect: {error: {message: "binary data: this does not look like a text file", line: 1, field: ""}}}
  # 5 MB in one line without a newline ("1,1,1,..."): must fail, not hang (ctest's timeout).
  - {name: imu_huge_single_line, kind: imu, format: euroc, generate: {repeat: "1,", bytes: 5242880},
     expect: {error: {message: "expected 7 comma-separated fields, got 2621440", line: 1, field: ""}}}
  # 5 MB of letters: taken as the header line, then nothing is left.
  - {name: imu_huge_header_line, kind: imu, format: euroc, generate: {repeat: "abcdefgh", bytes: 5242880},
     expect: {error: {message: "no data lines", line: 0, field: ""}}}

  # ---- trajectory reader (TUM unless `format` says otherwise) ----
  - {name: traj_empty, kind: trajectory, format: tum, file: traj_empty.tum,
     expect: {error: {message: "no data lines", line: 0, field: ""}}}
  - {name: traj_comments_only, kind: trajectory, format: tum, file: traj_comments_only.tum,
     expect: {error: {message: "no data lines", line: 0, field: ""}}}
  - {name: traj_single_pose, kind: trajectory, format: tum, file: traj_single_pose.tum, expect: {accepted: {count: 1}}}
  - {name: traj_crlf_bom, kind: trajectory, format: tum, file: traj_crlf_bom.tum, expect: {accepted: {count: 10}}}
  # TUM separates by any blanks, tabs included.
  - {name: traj_tabs, kind: trajectory, format: tum, file: traj_tabs.tum, expect: {accepted: {count: 10}}}
  - {name: traj_truncated_last_line, kind: trajectory, format: tum, file: traj_truncated_last_line.tum,
     expect: {error: {message: "expected 8 space-separated fields, got 3; the last line is cut: truncated file?", line: 12, field: ""}}}
  - {name: traj_time_backwards, kind: trajectory, format: tum, file: traj_time_backwards.tum,
     expect: {error: {message: "on line 6 is not after", line: 6, field: timestamp}}}
  - {name: traj_ns_as_seconds, kind: trajectory, format: tum, file: traj_ns_as_seconds.tum,
     expect: {error: {message: "values this large look like nanoseconds", line: 2, field: timestamp}}}
  - {name: traj_constant_quaternion, kind: trajectory, format: tum, file: traj_constant_quaternion.tum,
     expect: {accepted: {count: 10}}}
  # w first where TUM declares x first: still unit norm, so the reader cannot tell.
  - {name: traj_quaternion_wxyz, kind: trajectory, format: tum, file: traj_quaternion_wxyz.tum,
     expect: {accepted: {count: 10}}}
  - {name: traj_binary_as_tum, kind: trajectory, format: tum, file: imu_binary.bin,
     expect: {error: {message: "binary data", line: 1, field: ""}}}
  - {name: traj_huge_single_line, kind: trajectory, format: tum, generate: {repeat: "1 ", bytes: 5242880},
     expect: {error: {message: "expected 8 space-separated fields, got 2621440", line: 1, field: ""}}}

  # ---- calibrate runs on derived companion files (transforms in bad_input_test.cpp) ----
  - {name: calib_zero_gyro, kind: calibrate, imu: zero_gyro, trajectory: none,
     expect: {exit: 3, stderr: ["calibration not trustworthy"]}}
  - {name: calib_constant_quaternion, kind: calibrate, imu: none, trajectory: freeze_quaternion,
     expect: {exit: 3, stderr: ["calibration not trustworthy"]}}
  - {name: calib_single_pose, kind: calibrate, imu: none, trajectory: first_pose_only,
     expect: {exit: 3, stderr: ["needs at least 10 camera poses"]}}
  # Was a bug: the clock-base search paired the camera's second half with unrelated IMU data and
  # exited 0. Streams that overlap by less than 3 s are now an input error naming both ranges.
  - {name: calib_overlap_half_second, kind: calibrate, imu: first_25s, trajectory: after_24_5s,
     expect: {exit: 2, stderr: ["camera stamps [", "IMU stamps [", "overlap by 0.4", "at least 3 s"]}}
  - {name: calib_overlap_half_second_same_clock, kind: calibrate, imu: first_25s, trajectory: after_24_5s,
     config: "time_offset: {detect_clock_offset: false}",
     expect: {exit: 2, stderr: ["camera stamps [", "IMU stamps [", "overlap by 0.4", "at least 3 s"]}}
  # Was a bug: the ranges were printed with 6 significant digits ("[1.40372e+09, 1.40372e+09] s").
  - {name: calib_overlap_message_precision, kind: calibrate, imu: first_25s, trajectory: after_24_5s,
     config: "time_offset: {detect_clock_offset: false}",
     expect: {exit: 2, stderr: ["camera stamps [1403715313.", "IMU stamps [1403715288."]}}
  - {name: calib_degps_as_radps, kind: calibrate, imu: gyro_times_57_3, trajectory: none,
     expect: {exit: 3, stderr: ["looks like deg/s"]}}
  # Was a bug (exit 0 with a wrong q_imu_cam); now the implausible residuals fail the run.
  - {name: calib_quaternion_wxyz, kind: calibrate, imu: none, trajectory: quaternion_wxyz,
     expect: {exit: 3, stderr: ["calibration not trustworthy", "rotations disagree", "w-first"]}}
  # The noise-based acceptance (analysis/rotation_agreement.hpp) must still refuse these, and the
  # message names the reading that fits; pose misreadings that are equivalent for the rotations
  # are told apart by step-2 fits (pipeline/readings.hpp).
  - {name: calib_inverse_poses, kind: calibrate, imu: none, trajectory: inverse_poses,
     expect: {exit: 3, stderr: ["rotations disagree", "inverted"]}}
  - {name: calib_swapped_gyro_accel, kind: calibrate, imu: swap_gyro_accel, trajectory: none,
     expect: {exit: 3, stderr: ["rotations disagree", "columns look swapped"]}}
  - {name: calib_imu_from_another_recording, kind: calibrate, imu: other_recording, trajectory: none,
     expect: {exit: 3, stderr: ["rotations disagree", "may not belong together"]}}
