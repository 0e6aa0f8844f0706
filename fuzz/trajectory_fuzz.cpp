// libFuzzer target: parse_trajectory_text over arbitrary bytes for the tum, euroc_csv and generic
// layouts (and the tool presets, which share the code). InputError is the expected rejection;
// anything else, or a trajectory that breaks the reader's guarantees, is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/trajectory_reader.hpp"

namespace {
// Known finding (tests/hardening/regression_test.cpp, DuplicateStampKeepsQuaternionSignContinuous):
// CAMIMU_FUZZ_IGNORE_SIGN=1 skips the sign-continuity check so the fuzzer can look further.
bool g_check_sign = true;

// The guarantees of trajectory_reader.hpp: at least one pose, strictly increasing stamps,
// finite positions, unit and sign-continuous quaternions.
void check_trajectory(const camimu::Trajectory& t) {
  if (t.poses.empty()) __builtin_trap();
  for (size_t i = 0; i < t.poses.size(); ++i) {
    const auto& p = t.poses[i];
    if (!p.p_world_cam.allFinite() || !p.q_world_cam.coeffs().allFinite()) __builtin_trap();
    if (std::abs(p.q_world_cam.norm() - 1.0) > 1e-9) __builtin_trap();
    if (i > 0) {
      const auto& prev = t.poses[i - 1];
      if (p.t_ns <= prev.t_ns) __builtin_trap();
      if (g_check_sign && prev.q_world_cam.coeffs().dot(p.q_world_cam.coeffs()) < 0) __builtin_trap();
    }
  }
}

void parse(std::string_view text, const camimu::TrajectoryFormat& format) {
  try {
    check_trajectory(camimu::parse_trajectory_text(text, "fuzz.traj", format));
  } catch (const camimu::InputError&) {}
}

camimu::TrajectoryFormat of_kind(camimu::TrajectoryFormat::Kind kind) {
  camimu::TrajectoryFormat f;
  f.kind = kind;
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  camimu::log::set_level(camimu::log::Level::quiet);
  const char* ignore = std::getenv("CAMIMU_FUZZ_IGNORE_SIGN");
  g_check_sign = !(ignore != nullptr && std::string_view(ignore) == "1");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using Kind = camimu::TrajectoryFormat::Kind;
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  parse(text, of_kind(Kind::tum));
  parse(text, of_kind(Kind::euroc_csv));

  camimu::TrajectoryFormat generic = of_kind(Kind::generic);  // ',' separated, w first, ns, inverted
  generic.delimiter = ',';
  generic.col_q[0] = 5, generic.col_q[1] = 6, generic.col_q[2] = 7, generic.col_q[3] = 4;
  generic.time_unit = camimu::TimeUnit::ns;
  generic.rotation = camimu::PoseRotation::R_cam_world;
  generic.position = camimu::PosePosition::p_cam_world;
  parse(text, generic);

  camimu::TrajectoryFormat generic_blank = of_kind(Kind::generic);  // blanks, time last, ms
  generic_blank.col_t = 8;
  generic_blank.time_unit = camimu::TimeUnit::ms;
  parse(text, generic_blank);

  for (Kind k : {Kind::orbslam3, Kind::orbslam3_euroc_gt, Kind::openvins, Kind::vins_fusion, Kind::hand_eye_csv,
                 Kind::rostopic_csv, Kind::ros2_csv})
    parse(text, of_kind(k));
  return 0;
}
