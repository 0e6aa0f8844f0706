#include "camimu/pipeline/intrinsics_diagnosis.hpp"

#include <fmt/format.h>

#include "camimu/core/log.hpp"
#include "camimu/pipeline/calibrate.hpp"

namespace camimu {

double intrinsics_f_statistic(const ResidualSummary& without, const ResidualSummary& with) {
  const double n0 = static_cast<double>(without.after.count), n1 = static_cast<double>(with.after.count);
  if (n0 == 0 || n1 == 0 || with.after.rms <= 0) return 0.0;
  const double rss0 = without.after.rms * without.after.rms * n0, rss1 = with.after.rms * with.after.rms * n1;
  const double components = 3.0 * n1;
  if (components <= 12) return 0.0;
  return ((rss0 - rss1) / 12.0) / (rss1 / (components - 12.0));
}

std::string intrinsics_cause(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config,
                             const CalibrationResult& refused) {
  if (!config.estimate_full || !config.diagnose_readings || config.imu_intrinsics == "scale-misalignment" ||
      refused.imu_intrinsics.any_gyro())
    return "";
  CalibrateConfig trial = config;
  trial.imu_intrinsics = "scale-misalignment";
  trial.diagnose_readings = false;  // one trial, no diagnosis of its own
  CalibrationResult t;
  {
    const log::Scoped quiet(log::Level::quiet);
    t = calibrate_data(imu, trajectory, trial);
  }
  const double F = intrinsics_f_statistic(refused.rotation_residuals, t.rotation_residuals);
  log::info("intrinsics diagnosis: scale-misalignment trial " + std::string(status_name(t.status)) + ", F " +
            std::to_string(F));
  if (t.status != Status::ok || !(F > kIntrinsicsChi2_12 / 12.0)) return "";
  const Eigen::Matrix3d Mg = t.imu_intrinsics.gyro_matrix(), Ma = t.imu_intrinsics.accel_matrix();
  return fmt::format(
      "the IMU's intrinsics are the cause: with --imu-intrinsics scale-misalignment the rotation "
      "residuals fall from {:.3g} to {:.3g} deg rms (F = {:.3g} over 12 entries, above {:.3g}) and the run is ok, "
      "with gyro_matrix diagonal [{:.4f} {:.4f} {:.4f}] and accel_matrix diagonal [{:.4f} {:.4f} {:.4f}]",
      refused.rotation_residuals.after.rms, t.rotation_residuals.after.rms, F, kIntrinsicsChi2_12 / 12.0, Mg(0, 0),
      Mg(1, 1), Mg(2, 2), Ma(0, 0), Ma(1, 1), Ma(2, 2));
}

}  // namespace camimu
