#include "camimu/analysis/gyro_only_check.hpp"

#include <algorithm>
#include <cmath>

#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {}  // namespace

bool check_against_gyro_only(const Step1Result& s1, const Step1State& final_state,
                             const ObservabilityThresholds& thresholds, GyroOnly& out) {
  bool inconsistent = false;
  if (s1.information.H.rows() > 0) {
    const ParameterVerdicts v1 = analyse_information(s1.information, s1.information, thresholds);
    out.q_imu_cam = s1.state.q_imu_cam;
    out.time_offset_s = s1.state.time_offset_s;
    const std::vector<std::string>& names = s1.information.names;
    // The predicted information (IMU-predicted camera rotations, calib/predicted_intervals.hpp)
    // is what the motion itself determines: camera noise cannot lend the yaw of a yaw-only motion
    // (29 deg off in step 1 there, and rightly moved by step 2) a spurious certainty.
    // Each statistic takes the smaller of its values on the measured and the predicted
    // information, so neither a noise-made nor a structure-only certainty raises a conflict.
    const bool have_predicted = s1.predicted_information.H.rows() == s1.information.H.rows();
    // Information of the listed dimensions with every other one marginalised (Schur complement).
    auto marginal = [&](const Eigen::MatrixXd& H, const std::vector<int>& keep) {
      std::vector<int> rest;
      for (int i = 0; i < static_cast<int>(names.size()); ++i)
        if (std::find(keep.begin(), keep.end(), i) == keep.end()) rest.push_back(i);
      Eigen::MatrixXd Hkk(keep.size(), keep.size()), Hkr(keep.size(), rest.size()), Hrr(rest.size(), rest.size());
      for (size_t a = 0; a < keep.size(); ++a) {
        for (size_t b = 0; b < keep.size(); ++b) Hkk(a, b) = H(keep[a], keep[b]);
        for (size_t b = 0; b < rest.size(); ++b) Hkr(a, b) = H(keep[a], rest[b]);
      }
      for (size_t a = 0; a < rest.size(); ++a)
        for (size_t b = 0; b < rest.size(); ++b) Hrr(a, b) = H(rest[a], rest[b]);
      if (rest.empty()) return Hkk;
      return Eigen::MatrixXd(Hkk - Hkr * Hrr.ldlt().solve(Eigen::MatrixXd(Hkr.transpose())));
    };
    auto index_of = [&](const std::string& name) {
      const auto it = std::find(names.begin(), names.end(), name);
      return it == names.end() ? -1 : static_cast<int>(it - names.begin());
    };
    const int ix = index_of("rotation.x"), it = index_of("time_offset_s");
    if (ix >= 0) {
      out.rotation_sigma_deg = Eigen::Vector3d(v1.covariance.block<3, 3>(ix, ix).diagonal().cwiseSqrt() * kRadToDeg);
      const Eigen::Vector3d d =
          lie::log(s1.state.q_imu_cam.toRotationMatrix().transpose() * final_state.q_imu_cam.toRotationMatrix());
      out.rotation_change_deg = d.norm() * kRadToDeg;
      const std::vector<int> rot{ix, ix + 1, ix + 2};
      double chi2 = d.dot(marginal(s1.information.H, rot) * d);
      if (have_predicted) chi2 = std::min(chi2, d.dot(marginal(s1.predicted_information.H, rot) * d));
      out.rotation_chi2 = chi2 / v1.variance_factor;
      if (out.rotation_chi2 > kGyroOnlyMaxRotationChi2) inconsistent = true;
    }
    if (it >= 0) {
      out.time_offset_sigma_s = std::sqrt(v1.covariance(it, it));
      double h = marginal(s1.information.H, {it})(0, 0);
      if (have_predicted) h = std::min(h, marginal(s1.predicted_information.H, {it})(0, 0));
      out.time_offset_z =
          (final_state.time_offset_s - s1.state.time_offset_s) * std::sqrt(std::max(0.0, h) / v1.variance_factor);
      if (std::abs(out.time_offset_z) > kGyroOnlyMaxOffsetZ) inconsistent = true;
    }
    out.consistent = !inconsistent;
  }
  return !inconsistent;
}

}  // namespace camimu
