#include "camimu/pipeline/reading_diagnosis.hpp"

#include <cmath>
#include <algorithm>
#include <functional>
#include <sstream>

#include "camimu/analysis/rotation_agreement.hpp"
#include "camimu/calib/step1.hpp"
#include "camimu/sync/time_alignment.hpp"

namespace camimu {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

// Excess ratio of a quick rotation-only calibration of (imu, poses), or +inf when it cannot run.
double quick_excess(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses, double offset_s,
                    double sigma_c, const SolverOptions& options, double search_window_s, bool realign) {
  Step1State x;
  x.time_offset_s = offset_s;
  if (realign) {  // a misreading also misled the alignment: align this reading on its own
    TimeAlignmentOptions a;
    a.search_window_s = search_window_s;
    a.detect_clock_offset = false;
    try {
      x.time_offset_s = align_time(imu, poses, a).time_offset_s;
    } catch (const std::exception&) {
      return HUGE_VAL;
    }
  }
  const IntervalSet set = build_intervals(imu, poses, x, options, false);
  if (set.rotation.size() < 10) return HUGE_VAL;
  const RotationInit init = initial_rotation(set, poses, options);
  if (init.windows_used < 3) return HUGE_VAL;
  x.q_imu_cam = init.q_imu_cam;
  x.gyro_bias_radps = initial_gyro_bias(set, x.q_imu_cam);
  const RotationAgreement a =
      rotation_agreement(set, poses, x, sigma_c, options.imu_noise.gyro_noise_density_radps_sqrthz);
  return a.windows > 0 && a.agree ? a.residual_ratio : HUGE_VAL;  // residual ratio: ties at excess 0 still rank
}

}  // namespace

std::string diagnose_readings(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                              double offset_s, double norm_ratio, double sigma_c, const SolverOptions& options,
                              double search_window_s) {
  const double deg = 1.0 / kRadPerDeg;
  if (norm_ratio > deg / 3 && norm_ratio < deg * 3)
    return "the gyro rotates ~" + std::to_string(static_cast<int>(std::lround(norm_ratio))) +
           "x more than the camera: it looks like deg/s read as rad/s (imu.units.gyro: deg/s)";
  if (norm_ratio > 0 && norm_ratio < 3 / deg && norm_ratio > 1 / (3 * deg))
    return "the gyro rotates ~" + std::to_string(static_cast<int>(std::lround(1 / norm_ratio))) +
           "x less than the camera: it looks like rad/s read as deg/s";
  struct Reading {
    const char* what;
    std::function<void(StampedPose&)> pose;
    bool swap_imu;
  };
  const std::vector<Reading> readings = {
      {"the trajectory's quaternions look w-first (qw qx qy qz) but were read x-first: reorder the columns or "
       "use the matching format",
       [](StampedPose& p) {
         const Eigen::Quaterniond q = p.q_world_cam;  // read (x, y, z, w) = file (w, x, y, z)
         p.q_world_cam = Eigen::Quaterniond(q.x(), q.y(), q.z(), q.w()).normalized();
       },
       false},
      {"the trajectory's quaternions look x-first (qx qy qz qw) but were read w-first",
       [](StampedPose& p) {
         const Eigen::Quaterniond q = p.q_world_cam;  // read (w, x, y, z) = file (x, y, z, w)
         p.q_world_cam = Eigen::Quaterniond(q.z(), q.w(), q.x(), q.y()).normalized();
       },
       false},
      {"the poses look inverted: the file holds T_cam_world (use poses: T_cam_world)",
       [](StampedPose& p) {
         p.q_world_cam = p.q_world_cam.conjugate();
         p.p_world_cam = -(p.q_world_cam * p.p_world_cam);
       },
       false},
      {"the IMU's gyro and accelerometer columns look swapped", nullptr, true},
  };
  // Every reading that passes, best first; near-ties (within 1.5x of the best residual) are all
  // named: on a trajectory whose orientation barely changes, some misreadings are equivalent.
  std::vector<std::pair<double, std::string>> fits;
  for (const Reading& r : readings) {
    std::vector<StampedPose> p = poses;
    if (r.pose)
      for (auto& x : p) r.pose(x);
    std::vector<ImuSample> m;
    if (r.swap_imu) {
      m = imu;
      for (auto& s : m) std::swap(s.gyro_radps, s.accel_mps2);
    }
    const double e = quick_excess(r.swap_imu ? m : imu, p, offset_s, sigma_c, options, search_window_s, true);
    if (std::isfinite(e)) fits.emplace_back(e, r.what);
  }
  std::sort(fits.begin(), fits.end());
  if (!fits.empty()) {
    std::ostringstream o;
    o.precision(2);
    o << (fits.size() > 1 && fits[1].first < 1.5 * fits[0].first ? "It looks like one of: " : "It looks like: ");
    for (size_t k = 0; k < fits.size() && fits[k].first < 1.5 * fits[0].first; ++k)
      o << (k ? "; or " : "") << fits[k].second << " (read so, the residual is " << 100 * fits[k].first
        << " % of the camera's rotation)";
    return o.str();
  }
  return "no other reading of the quaternion order, pose direction, gyro/accel columns or gyro units fits: the "
         "files may not belong together (an IMU from another recording?), or the time offset is outside the "
         "search window (alignment.search_window_s)";
}

}  // namespace camimu
