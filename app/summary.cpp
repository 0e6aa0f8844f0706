#include "summary.hpp"

#include <cmath>

#include <fmt/format.h>

#include "camimu/report/calibration_yaml.hpp"

namespace camimu::app {

void print_summary(std::FILE* out, const CalibrationResult& r, const std::string& output_dir,
                   const std::vector<std::string>& files) {
  const Eigen::Matrix4d T = T_imu_cam_matrix(r);
  const Eigen::Quaterniond q = r.q_imu_cam.normalized();
  std::fprintf(out, "camimu calibrate: status %s (%s)\n", status_name(r.status), estimate_name(r.estimate));
  // The result is named for what the poses are of (trajectory.frame): T_imu_cam, T_imu_body, ...
  const std::string f = result_frame(r);
  const char* fr = f.c_str();
  std::fprintf(out, "  T_imu_%s (p_imu = T_imu_%s * p_%s):\n", fr, fr, fr);
  for (int i = 0; i < 4; ++i) std::fprintf(out, "    [% .6f % .6f % .6f % .6f]\n", T(i, 0), T(i, 1), T(i, 2), T(i, 3));
  std::fprintf(out, "  q_imu_%s_xyzw: [% .6f % .6f % .6f % .6f]\n", fr, q.x(), q.y(), q.z(), q.w());
  auto sig3 = [](const std::optional<Eigen::Vector3d>& s, double f) {
    if (!s) return std::string("not determined");
    return fmt::format("[{:.3g} {:.3g} {:.3g}]", (*s)(0) * f, (*s)(1) * f, (*s)(2) * f);
  };
  auto sig1 = [](const std::optional<double>& s) { return s ? std::to_string(*s) : std::string("not determined"); };
  std::fprintf(out, "  rotation sigma [deg]: %s\n", sig3(r.sigma.rotation_deg, 1).c_str());
  if (r.p_imu_cam_m)
    std::fprintf(out, "  p_imu_%s [mm]: [%.2f %.2f %.2f]  sigma [mm]: %s\n", fr, 1e3 * r.p_imu_cam_m->x(),
                 1e3 * r.p_imu_cam_m->y(), 1e3 * r.p_imu_cam_m->z(), sig3(r.sigma.translation_m, 1e3).c_str());
  std::fprintf(out, "  time_offset_s: %+.6f (t_imu = t_%s + time_offset_s)  sigma: %s\n", r.time_offset_s, fr,
               sig1(r.sigma.time_offset_s).c_str());
  if (r.clock_offset_s != 0) std::fprintf(out, "  clock_offset_s: %.0f (clock-base shift)\n", r.clock_offset_s);
  std::fprintf(out, "  gyro_bias_radps: [%.5f %.5f %.5f]  sigma: %s\n", r.gyro_bias_radps.x(), r.gyro_bias_radps.y(),
               r.gyro_bias_radps.z(), sig3(r.sigma.gyro_bias_radps, 1).c_str());
  if (r.accel_bias_mps2)
    std::fprintf(out, "  accel_bias_mps2: [%.4f %.4f %.4f]  sigma: %s\n", r.accel_bias_mps2->x(),
                 r.accel_bias_mps2->y(), r.accel_bias_mps2->z(), sig3(r.sigma.accel_bias_mps2, 1).c_str());
  if (r.scale_mode == ScaleMode::free)
    std::fprintf(out, "  scale: %.5f  sigma: %s\n", r.scale, sig1(r.sigma.scale).c_str());
  std::fprintf(out, "  rotation residual rms [deg]: %.4f before -> %.4f after (%zu intervals, %zu outliers)\n",
               r.rotation_residuals.before.rms, r.rotation_residuals.after.rms, r.rotation_residuals.after.count,
               r.rotation_residuals.outliers);
  if (r.position_residuals)
    std::fprintf(out, "  position residual rms [mm]: %.3f before -> %.3f after\n",
                 1e3 * r.position_residuals->before.rms, 1e3 * r.position_residuals->after.rms);
  size_t weak = 0, unobs = 0;
  for (const auto& p : r.observability.parameters) {
    weak += p.verdict == Verdict::weak;
    unobs += p.verdict == Verdict::unobservable;
  }
  std::fprintf(out, "  observability: %zu weak, %zu unobservable parameter components\n", weak, unobs);
  std::fprintf(out, "  solver: %d iterations, %s, %.3f s\n", r.solver.iterations, r.solver.termination.c_str(),
               r.solver.time_s);
  if (files.empty()) {
    std::fprintf(out, "  wrote: nothing (result not trustworthy)\n");
    return;
  }
  std::fprintf(out, "  wrote:");
  for (const auto& f : files) std::fprintf(out, " %s/%s", output_dir.c_str(), f.c_str());
  std::fprintf(out, "\n");
}

}  // namespace camimu::app
