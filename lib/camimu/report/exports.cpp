// Exports of a calibration result in other tools' layouts (exports.hpp, docs/conventions.md).
#include "camimu/report/exports.hpp"

#include <Eigen/QR>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>

#include <fmt/format.h>

#include "camimu/core/errors.hpp"
#include "camimu/core/version.hpp"
#include "camimu/report/calibration_yaml.hpp"

namespace camimu {
namespace {

// Shortest round-tripping decimal (%.17g would print 0.1 as 0.10000000000000001); always has a
// '.' or an exponent, so YAML and OpenCV FileStorage read it as a real number.
std::string num(double v) {
  std::string s;
  for (int precision = 15; precision <= 17; ++precision) {
    s = fmt::format("{:.{}g}", v, precision);
    if (std::strtod(s.c_str(), nullptr) == v) break;
  }
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 'n': nan/inf stay as they are
  return s;
}

double total_offset_s(const CalibrationResult& r) { return r.clock_offset_s + r.time_offset_s; }
int64_t total_offset_ns(const CalibrationResult& r) {
  return static_cast<int64_t>(std::llround(total_offset_s(r) * 1e9));
}

std::string header_line(const std::string& what) {
  return "# " + what + " written by camimu " + std::string(kVersion) + ".\n";
}
std::string rotation_only_note(const CalibrationResult& r) {
  return r.p_imu_cam_m ? "" : "# Translation was not estimated (rotation-only run): it is written as zero.\n";
}
std::string clock_note(const CalibrationResult& r) {
  if (r.clock_offset_s == 0) return "";
  return "# The offset includes camimu's clock_offset_s = " + num(r.clock_offset_s) +
         " s (clock-base shift) plus time_offset_s = " + num(r.time_offset_s) + " s.\n";
}

// Formats with one constant offset: the drift is not representable, so the offset written is the
// one at the reference stamp (time_offset_s holds there), and the header says so.
std::string drift_note(const CalibrationResult& r) {
  if (r.clock_drift_ppm == 0) return "";
  return "# The clock drift (clock_drift_ppm = " + fmt::format("{:.6g}", r.clock_drift_ppm) +
         ") is not representable here: the offset written is t_imu - t_cam at\n# t_cam = time_reference_s = " +
         num(r.time_reference_s) + " s (calibration.yaml); it changes by " + fmt::format("{:.6g}", r.clock_drift_ppm) +
         " us per second of\n# recording away from that stamp. The aligned-trajectory export applies the drift.\n";
}

// Rows of a 4x4 matrix as OpenCV `data: [...]`, one row per line.
std::string opencv_matrix(const std::string& key, const Eigen::Matrix4d& T, const char* dt) {
  std::string s = key + ": !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: " + dt + "\n   data: [";
  for (int r = 0; r < 4; ++r) {
    if (r > 0) s += "          ";
    for (int c = 0; c < 4; ++c) s += num(T(r, c)) + (r == 3 && c == 3 ? "]\n" : c == 3 ? ",\n" : ", ");
  }
  return s;
}

std::string kalibr_yaml_rows(const Eigen::Matrix4d& T, const std::string& indent) {
  std::string s;
  for (int r = 0; r < 4; ++r) {
    s += indent + "- [";
    for (int c = 0; c < 4; ++c) s += num(T(r, c)) + (c == 3 ? "]\n" : ", ");
  }
  return s;
}

// OpenVINS config/<dataset>/kalibr_imucam_chain.yaml: OpenVINS reads cam0.T_imu_cam (R_CtoI, p_CinI:
// camera into IMU, our T_imu_cam unchanged) and the optional cam0.timeshift_cam_imu, which becomes
// its calib_camimu_dt with t_imu = t_cam + dt (Kalibr's definition, ours).
std::string openvins_yaml(const CalibrationResult& r) {
  std::string s = "%YAML:1.0\n";
  s += header_line("OpenVINS kalibr_imucam_chain.yaml") + frame_note(r);
  s += "# T_imu_cam maps camera coordinates into the IMU frame (OpenVINS: R_CtoI, p_CinI); it is camimu's\n"
       "# T_imu_cam, the inverse of Kalibr's T_cam_imu.\n"
       "# timeshift_cam_imu [s]: t_imu = t_cam + timeshift_cam_imu (OpenVINS's calib_camimu_dt).\n";
  s += rotation_only_note(r) + clock_note(r) + drift_note(r);
  s += "\ncam0:\n";
  s += "  T_imu_cam: #rotation from camera to IMU R_CtoI, position of camera in IMU p_CinI\n";
  s += kalibr_yaml_rows(T_imu_cam_matrix(r), "    ");
  s += "  timeshift_cam_imu: " + num(total_offset_s(r)) + "\n";
  s += "  rostopic: /cam0/image_raw  # adjust to your image topic\n";
  s += "  # Placeholders: fill in from your camera calibration (camimu does not estimate intrinsics);\n"
       "  # OpenVINS needs all of them:\n"
       "  # cam_overlaps: []\n"
       "  # camera_model: pinhole\n"
       "  # distortion_coeffs: [k1, k2, p1, p2]\n"
       "  # distortion_model: radtan\n"
       "  # intrinsics: [fu, fv, cu, cv]\n"
       "  # resolution: [width, height]\n";
  return s;
}

// OpenVINS config/<dataset>/kalibr_imu_chain.yaml, the IMU intrinsics in its "kalibr" model
// (ov_core/ov_msckf's loader, Yang et al., RSS 2020):
//   w_m = Tw R_IMUtoGYRO w + Tg a + b_g,   a_m = Ta R_IMUtoACC a + b_a,
// measured from true, the loader takes Dw = Tw^-1, Da = Ta^-1. camimu's model is the same direction,
// a_m = accel_matrix a + bias (calibration.yaml imu_intrinsics), with the IMU frame the sensors'
// own axes: Ta = accel_matrix (lower triangular, as OpenVINS's kalibr Ta), R_IMUtoACC = I, and the
// gyro_matrix split as gyro_matrix = Tw R_IMUtoGYRO with Tw lower triangular (positive diagonal)
// and R_IMUtoGYRO a rotation: the LQ decomposition, from the QR decomposition gyro_matrix^T = Q R
// (Tw = R^T, R_IMUtoGYRO = Q^T, signs flipped so diag(R) > 0). No g-sensitivity (Tg = 0). camimu
// estimates no random walks, so the noise entries stay placeholders: merge the intrinsics into the
// file you already have.
std::string openvins_imu_yaml(const CalibrationResult& r) {
  auto rows = [](const Eigen::Matrix3d& A) {
    std::string s;
    for (int i = 0; i < 3; ++i) s += "    - [" + num(A(i, 0)) + ", " + num(A(i, 1)) + ", " + num(A(i, 2)) + "]\n";
    return s;
  };
  const Eigen::Matrix3d Ta = r.imu_intrinsics.accel_matrix();
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(r.imu_intrinsics.gyro_matrix().transpose());
  Eigen::Matrix3d Q = qr.householderQ(), R = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int k = 0; k < 3; ++k)
    if (R(k, k) < 0) {  // Q R = (Q S)(S R) with S = diag(+-1)
      Q.col(k) *= -1;
      R.row(k) *= -1;
    }
  const Eigen::Matrix3d Tw = R.transpose(), R_imu_to_gyro = Q.transpose();
  std::string s = "%YAML:1.0\n";
  s += header_line("OpenVINS kalibr_imu_chain.yaml (IMU intrinsics)");
  s += "# model kalibr: a_m = Ta R_IMUtoACC a + b_a, w_m = Tw R_IMUtoGYRO w + Tg a + b_g (measured from true);\n"
       "# Ta is camimu's imu_intrinsics.accel_matrix (imu_intrinsics.model: " +
       r.imu_intrinsics.model +
       "), Tw R_IMUtoGYRO its gyro_matrix.\n"
       "# Set calib_imu_intrinsics: false in estimator_config.yaml to keep them fixed.\n";
  s += "\nimu0:\n";
  s += "  T_i_b:\n    - [1.0, 0.0, 0.0, 0.0]\n    - [0.0, 1.0, 0.0, 0.0]\n    - [0.0, 0.0, 1.0, 0.0]\n"
       "    - [0.0, 0.0, 0.0, 1.0]\n";
  s += "  # Placeholders: fill in from your IMU's noise model (Allan deviation); camimu does not estimate\n"
       "  # random walks. OpenVINS needs all four:\n"
       "  # accelerometer_noise_density: [m/s^2/sqrt(Hz)]\n"
       "  # accelerometer_random_walk: [m/s^3/sqrt(Hz)]\n"
       "  # gyroscope_noise_density: [rad/s/sqrt(Hz)]\n"
       "  # gyroscope_random_walk: [rad/s^2/sqrt(Hz)]\n";
  s += "  rostopic: /imu0  # adjust to your IMU topic\n";
  s += "  time_offset: 0.0\n";
  s += "  update_rate: " + num(r.imu.rate_hz) + "\n";
  s += "  model: \"kalibr\"\n";
  s += "  Tw:\n" + rows(Tw);
  s += "  R_IMUtoGYRO:\n" + rows(R_imu_to_gyro);
  s += "  Ta:\n" + rows(Ta);
  s += "  R_IMUtoACC:\n" + rows(Eigen::Matrix3d::Identity());
  s += "  Tg:\n" + rows(Eigen::Matrix3d::Zero());
  return s;
}

// VINS-Fusion config: body_T_cam0 is the pose of cam0 in the body (= IMU) frame, p_imu = body_T_cam0 *
// p_cam, i.e. our T_imu_cam. td: VINS-Fusion adds td to every image stamp before pairing it with IMU
// samples (Estimator::processMeasurements integrates the IMU up to `feature time + td`; its configs say
// "readed image clock + td = real image clock (IMU clock)"), so t_imu = t_cam + td: td is our offset
// with the same sign.
std::string vins_fusion_yaml(const CalibrationResult& r) {
  std::string s = "%YAML:1.0\n";
  s += header_line("VINS-Fusion camera-IMU extrinsic and time offset (merge into your VINS config)") + frame_note(r);
  s +=
      "# body_T_cam0 maps cam0 coordinates into the body (IMU) frame: p_imu = body_T_cam0 * p_cam (camimu T_imu_cam).\n"
      "# td [s]: image clock + td = IMU clock, i.e. t_imu = t_cam + td (camimu time_offset_s, same sign).\n"
      "# Set estimate_extrinsic: 0 to keep body_T_cam0 fixed, estimate_td: 0 to keep td fixed.\n";
  s += rotation_only_note(r) + clock_note(r) + drift_note(r);
  s += opencv_matrix("body_T_cam0", T_imu_cam_matrix(r), "d");
  s += "td: " + num(total_offset_s(r)) + "\n";
  return s;
}

// Basalt calibration JSON (cereal): value0.T_imu_cam is a list of {px, py, pz, qx, qy, qz, qw}, the pose
// of each camera in the IMU frame (our T_imu_cam); cam_time_offset_ns: t_imu = t_cam + offset.
std::string basalt_json(const CalibrationResult& r) {
  const Eigen::Matrix4d T = T_imu_cam_matrix(r);
  const Eigen::Quaterniond q = r.q_imu_cam.normalized();
  std::string s = "{\n    \"value0\": {\n        \"T_imu_cam\": [\n            {\n";
  s += "                \"px\": " + num(T(0, 3)) + ",\n";
  s += "                \"py\": " + num(T(1, 3)) + ",\n";
  s += "                \"pz\": " + num(T(2, 3)) + ",\n";
  s += "                \"qx\": " + num(q.x()) + ",\n";
  s += "                \"qy\": " + num(q.y()) + ",\n";
  s += "                \"qz\": " + num(q.z()) + ",\n";
  s += "                \"qw\": " + num(q.w()) + "\n";
  s += "            }\n        ],\n";
  s += "        \"cam_time_offset_ns\": " + std::to_string(total_offset_ns(r)) + "\n    }\n}\n";
  return s;
}

// ORB-SLAM3 settings (File.version "1.0"): IMU.T_b_c1 = transformation from camera 1 to the body (IMU),
// p_imu = T_b_c1 * p_cam, our T_imu_cam. ORB-SLAM3 has no time-offset parameter.
std::string orbslam3_yaml(const CalibrationResult& r) {
  const double dt_s = total_offset_s(r);
  std::string s = "%YAML:1.0\n";
  s += header_line("ORB-SLAM3 settings fragment (File.version \"1.0\"; merge into your settings file)") + frame_note(r);
  s += "# IMU.T_b_c1 maps camera-1 coordinates into the body (IMU) frame: p_imu = T_b_c1 * p_cam (camimu T_imu_cam).\n";
  s += "# ORB-SLAM3 has no camera-IMU time-offset parameter: apply the offset to the timestamps yourself.\n"
       "# camimu estimated t_imu = t_cam + " +
       num(dt_s) + " s (" + std::to_string(total_offset_ns(r)) +
       " ns): add this to every image\n"
       "# timestamp (or subtract it from every IMU timestamp) before feeding the data to ORB-SLAM3.\n";
  s += rotation_only_note(r) + clock_note(r) + drift_note(r);
  s += opencv_matrix("IMU.T_b_c1", T_imu_cam_matrix(r), "f");
  return s;
}

// TUM trajectory (evo, rpg_trajectory_evaluation): "timestamp tx ty tz qx qy qz qw" per line, '#'
// comment lines. The IMU's poses (result.hpp AlignedPose): t_imu in seconds on the IMU clock,
// p_world_imu in metres, q_world_imu Hamilton x y z w.
std::string aligned_trajectory_tum(const CalibrationResult& r) {
  std::string s = header_line("Aligned trajectory (TUM format)");
  s += "# The IMU's pose in the trajectory's world frame: timestamp tx ty tz qx qy qz qw with\n"
       "# timestamp = t_imu [s] on the IMU clock, t_imu = t_cam + clock_offset_s + time_offset_s\n"
       "#   + clock_drift_ppm 1e-6 (t_cam - time_reference_s) = t_cam + " +
       num(total_offset_s(r)) + " + " + num(r.clock_drift_ppm) + " * 1e-6 * (t_cam - " + num(r.time_reference_s) +
       "),\n"
       "# p_world_imu [m] = scale * p_world_cam + R_world_cam * p_cam_imu (scale = " +
       num(r.scale) +
       "),\n"
       "# q_world_imu = q_world_cam * q_imu_cam^-1 (Hamilton, x y z w): T_world_imu = T_world_cam * T_cam_imu.\n";
  s += rotation_only_note(r);
  for (const AlignedPose& p : r.aligned_trajectory) {
    const Eigen::Quaterniond q = p.q_world_imu.normalized();
    fmt::format_to(std::back_inserter(s), "{:.9f} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\n", p.t_imu_s,
                   p.p_world_imu_m.x(), p.p_world_imu_m.y(), p.p_world_imu_m.z(), q.x(), q.y(), q.z(), q.w());
  }
  return s;
}

}  // namespace

std::vector<std::string> export_warnings(const CalibrationResult& r, const std::vector<std::string>& formats) {
  std::vector<std::string> out;
  if (r.clock_drift_ppm == 0) return out;
  for (const auto& f : formats)
    if (f == "basalt")  // JSON has no comments (the other formats' headers carry drift_note)
      out.push_back("basalt_calib_imu_cam.json: Basalt has one constant cam_time_offset_ns, so the clock drift (" +
                    fmt::format("{:.6g}", r.clock_drift_ppm) +
                    " ppm) is not in it: it is the offset at t_cam = time_reference_s = " + num(r.time_reference_s) +
                    " s");
  return out;
}

const std::vector<std::string>& known_export_formats() {
  static const std::vector<std::string> formats = {"kalibr",   "openvins", "vins-fusion",       "basalt",
                                                   "orbslam3", "json",     "aligned-trajectory"};
  return formats;
}

std::vector<std::pair<std::string, std::string>> export_files(const CalibrationResult& r, const std::string& format) {
  if (format == "kalibr") return {{"camchain-imucam.yaml", camchain_imucam_yaml(r)}};
  if (format == "openvins")
    return {{"kalibr_imucam_chain.yaml", openvins_yaml(r)}, {"kalibr_imu_chain.yaml", openvins_imu_yaml(r)}};
  if (format == "vins-fusion") return {{"vins_fusion_imu_cam.yaml", vins_fusion_yaml(r)}};
  if (format == "basalt") return {{"basalt_calib_imu_cam.json", basalt_json(r)}};
  if (format == "orbslam3") return {{"orbslam3_imu_cam.yaml", orbslam3_yaml(r)}};
  if (format == "json") return {{"calibration.json", doc::to_json(calibration_document(r), kCalibrationDigits)}};
  if (format == "aligned-trajectory") {
    if (r.aligned_trajectory.empty())
      throw InternalError(
          "aligned-trajectory export: the result carries no aligned poses (pipeline/aligned_outputs.hpp)");
    return {{"aligned_trajectory_tum.txt", aligned_trajectory_tum(r)}};
  }
  std::string list;
  for (const auto& k : known_export_formats()) list += (list.empty() ? "" : ", ") + k;
  throw UsageError("unknown export format '" + format + "' (available: " + list + ")");
}

}  // namespace camimu
