// Calibration exports in the layouts of the tools users run next (`calibrate --export FORMAT`).
// Every export writes the camera-IMU extrinsic and time offset in that tool's own convention; the
// mapping from camimu's numbers is documented in docs/conventions.md and in each file's header.
//
//   kalibr       camchain-imucam.yaml      cam0.T_cam_imu (= inverse of T_imu_cam), timeshift_cam_imu
//   openvins     kalibr_imucam_chain.yaml  cam0.T_imu_cam, timeshift_cam_imu (OpenVINS's Kalibr-style file)
//                kalibr_imu_chain.yaml     imu0 intrinsics, model kalibr: Ta = accel_matrix, Tw = I
//   vins-fusion  vins_fusion_imu_cam.yaml  OpenCV YAML: body_T_cam0 (= T_imu_cam), td
//   basalt       basalt_calib_imu_cam.json value0.T_imu_cam[0] {px..qw}, value0.cam_time_offset_ns
//   orbslam3     orbslam3_imu_cam.yaml     OpenCV YAML: IMU.T_b_c1 (= T_imu_cam); the time offset only
//                                          as a comment (ORB-SLAM3 has no such parameter)
//   json         calibration.json          every key of calibration.yaml, as JSON, from the same typed
//                                          document (calibration_yaml.hpp calibration_document)
//   aligned-trajectory aligned_trajectory_tum.txt the IMU's poses (TUM: t_imu tx ty tz qx qy qz qw),
//                                          metric, on the IMU clock (result.hpp AlignedPose)
//
// All offsets exported are the total t_imu - t_cam = clock_offset_s + time_offset_s, as in
// camchain-imucam.yaml. The sign is the same in every tool listed (t_imu = t_cam + offset).
// With a clock drift (clock_drift_ppm != 0) that is the offset at t_cam = time_reference_s: the
// files with comments say the drift is not representable; Basalt's JSON cannot, so
// export_warnings() gives a run warning for it. json and aligned-trajectory carry the drift.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "camimu/analysis/calibration_result.hpp"

namespace camimu {

// The export formats export_files() knows, in the order above.
const std::vector<std::string>& known_export_formats();

// (file name relative to the output directory, content) of one export format.
// Throws UsageError for an unknown format.
std::vector<std::pair<std::string, std::string>> export_files(const CalibrationResult& r, const std::string& format);

// Run warnings for exporting `formats` from `r`: a drift an export cannot state (see above).
std::vector<std::string> export_warnings(const CalibrationResult& r, const std::vector<std::string>& formats);

}  // namespace camimu
