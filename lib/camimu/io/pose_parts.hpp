// One pose from what a trajectory source holds: a quaternion (as read, not yet normalised), a
// position, and what they mean (TrajectoryFormat::rotation / position). Shared by the text reader
// (io/trajectory_reader.cpp) and the recording reader (io/topic_readers.cpp), so both give
// T_world_cam bit for bit alike from the same numbers.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "camimu/core/types.hpp"
#include "camimu/io/formats.hpp"

namespace camimu::io_detail {

// Quaternions whose norm was off by more than the silent tolerance (one warning sums them up).
struct NormStats {
  size_t count = 0;
  double worst_deviation = 0;
  size_t worst_line = 0;
};

// Normalises q (|norm - 1| up to 1e-3 silently, up to 0.1 counted in `norms`, beyond that or a
// zero quaternion: InputError at path:line, field "quaternion"), conjugates it when the source
// stores conj(q_world_cam), and converts the parts to T_world_cam:
//   R_world_cam = R_cam_world^T;  p_world_cam = -R_world_cam * t_cam_world.
// `line` is the file line, or the message number for recordings.
StampedPose pose_from_parts(int64_t t_ns, Eigen::Quaterniond q, const Eigen::Vector3d& position,
                            bool conjugate_quaternion, const TrajectoryFormat& format, const std::string& path,
                            size_t line, NormStats& norms);

// Flips q -> -q when its dot with the previous kept pose's is negative (sign continuity);
// `previous` null for the first pose.
void make_sign_continuous(const StampedPose* previous, StampedPose& pose);

// The trajectory's warning for `norms`, "" when no quaternion was off. `where` names the
// position kind: "line" or "message".
std::string norm_warning(const NormStats& norms, const char* where);

}  // namespace camimu::io_detail
