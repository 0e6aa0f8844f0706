#include "camimu/pipeline/gates.hpp"

#include <cmath>
#include <sstream>

#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {
std::string fail(const std::string& gate, double value, double limit, const std::string& unit) {
  std::ostringstream s;
  s.precision(4);
  s << "gate " << gate << " failed: " << value << " " << unit << " > " << limit << " " << unit << " (by "
    << value - limit << " " << unit << ")";
  return s.str();
}
}  // namespace

std::vector<std::string> check_gates(const CalibrationResult& r, const QualityGates& g) {
  std::vector<std::string> out;
  if (g.max_rotation_residual_deg && r.rotation_residuals.after.rms > *g.max_rotation_residual_deg)
    out.push_back(fail("max_rotation_residual_deg (rms after)", r.rotation_residuals.after.rms,
                       *g.max_rotation_residual_deg, "deg"));
  if (g.max_sigma_rotation_deg) {
    if (!r.sigma.rotation_deg)
      out.push_back("gate max_sigma_rotation_deg failed: the rotation sigma is not determined");
    else if (r.sigma.rotation_deg->maxCoeff() > *g.max_sigma_rotation_deg)
      out.push_back(fail("max_sigma_rotation_deg", r.sigma.rotation_deg->maxCoeff(), *g.max_sigma_rotation_deg, "deg"));
  }
  if (g.max_sigma_time_offset_s) {
    if (!r.sigma.time_offset_s)
      out.push_back("gate max_sigma_time_offset_s failed: the time-offset sigma is not determined");
    else if (*r.sigma.time_offset_s > *g.max_sigma_time_offset_s)
      out.push_back(fail("max_sigma_time_offset_s", *r.sigma.time_offset_s, *g.max_sigma_time_offset_s, "s"));
  }
  if (g.max_sigma_translation_m) {
    if (!r.sigma.translation_m)
      out.push_back("gate max_sigma_translation_m failed: the translation sigma is not determined");
    else if (r.sigma.translation_m->maxCoeff() > *g.max_sigma_translation_m)
      out.push_back(
          fail("max_sigma_translation_m", r.sigma.translation_m->maxCoeff(), *g.max_sigma_translation_m, "m"));
  }
  if (g.expect_T_imu_cam) {
    const Eigen::Matrix3d R_exp = g.expect_T_imu_cam->topLeftCorner<3, 3>();
    const double err_deg =
        lie::log(R_exp.transpose() * r.q_imu_cam.normalized().toRotationMatrix()).norm() * 180.0 / kPi;
    if (err_deg > g.tolerance_deg) out.push_back(fail("expect.T_imu_cam rotation", err_deg, g.tolerance_deg, "deg"));
    if (r.p_imu_cam_m) {
      const double err_m = (*r.p_imu_cam_m - g.expect_T_imu_cam->topRightCorner<3, 1>()).norm();
      if (err_m > g.tolerance_m) out.push_back(fail("expect.T_imu_cam translation", err_m, g.tolerance_m, "m"));
    }
  }
  if (g.expect_time_offset_s) {
    const double err = std::abs(r.time_offset_s + r.clock_offset_s - *g.expect_time_offset_s);
    if (err > g.tolerance_s) out.push_back(fail("expect.time_offset_s", err, g.tolerance_s, "s"));
  }
  return out;
}

}  // namespace camimu
