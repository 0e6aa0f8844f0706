#include "camimu/io/pose_parts.hpp"

#include <cmath>

#include <fmt/format.h>

#include "camimu/core/errors.hpp"

namespace camimu::io_detail {
namespace {

constexpr double kSilentNormTolerance = 1e-3;  // |norm-1| up to this: normalise silently
constexpr double kMaxNormDeviation = 0.1;      // up to this: normalise and warn; beyond: error

}  // namespace

StampedPose pose_from_parts(int64_t t_ns, Eigen::Quaterniond q, const Eigen::Vector3d& position,
                            bool conjugate_quaternion, const TrajectoryFormat& format, const std::string& path,
                            size_t line, NormStats& norms) {
  StampedPose pose;
  pose.t_ns = t_ns;
  pose.p_world_cam = position;
  const double norm = q.norm();
  if (!(norm > 1e-12)) throw InputError(path, line, "quaternion", "zero quaternion");
  const double deviation = std::abs(norm - 1.0);
  if (deviation > kMaxNormDeviation)
    throw InputError(path, line, "quaternion",
                     "quaternion norm " + fmt::format("{:.6g}", norm) + " is too far from 1 (|norm - 1| > " +
                         fmt::format("{:g}", kMaxNormDeviation) + "): check the column order");
  if (deviation > kSilentNormTolerance) {
    ++norms.count;
    if (deviation > norms.worst_deviation) norms.worst_deviation = deviation, norms.worst_line = line;
  }
  q.coeffs() /= norm;
  if (conjugate_quaternion) q = q.conjugate();
  if (format.rotation == PoseRotation::R_cam_world) q = q.conjugate();
  if (format.position == PosePosition::p_cam_world) pose.p_world_cam = -(q * pose.p_world_cam);
  pose.q_world_cam = q;
  return pose;
}

void make_sign_continuous(const StampedPose* previous, StampedPose& pose) {
  if (previous && previous->q_world_cam.coeffs().dot(pose.q_world_cam.coeffs()) < 0)
    pose.q_world_cam.coeffs() = -pose.q_world_cam.coeffs();
}

std::string norm_warning(const NormStats& norms, const char* where) {
  if (norms.count == 0) return "";
  return std::to_string(norms.count) + " quaternion(s) had a norm off by more than " +
         fmt::format("{:g}", kSilentNormTolerance) +
         " (worst |norm - 1| = " + fmt::format("{:.3g}", norms.worst_deviation) + " on " + where + " " +
         std::to_string(norms.worst_line) + "); they were normalised";
}

}  // namespace camimu::io_detail
