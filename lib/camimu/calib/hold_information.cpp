#include "camimu/calib/hold_information.hpp"

#include <ceres/problem.h>

#include <algorithm>
#include <map>

#include "camimu/calib/cost_storage.hpp"
#include "camimu/calib/hold_prior.hpp"
#include "camimu/calib/right_quaternion_manifold.hpp"

namespace camimu {

Information hold_information(const HoldSpec& spec, const Step1State& state, const Eigen::Vector3d* p_imu_cam_m,
                             const Eigen::Vector3d* accel_bias_mps2, const std::vector<std::string>& names) {
  Information out;
  const Eigen::Index n = static_cast<Eigen::Index>(names.size());
  out.names = names;
  out.H = Eigen::MatrixXd::Zero(n, n);
  if (spec.empty()) return out;
  std::map<std::string, Eigen::Index> index;
  for (Eigen::Index i = 0; i < n; ++i) index[names[static_cast<size_t>(i)]] = i;
  auto has = [&](const std::string& name) { return index.count(name) > 0; };

  const Eigen::Quaterniond qn = state.q_imu_cam.normalized();
  double q[4] = {qn.x(), qn.y(), qn.z(), qn.w()};
  double bg[3] = {state.gyro_bias_radps.x(), state.gyro_bias_radps.y(), state.gyro_bias_radps.z()};
  double off[1] = {state.time_offset_s};
  double p[3] = {0, 0, 0}, ba[3] = {0, 0, 0};
  if (p_imu_cam_m) std::copy(p_imu_cam_m->data(), p_imu_cam_m->data() + 3, p);
  if (accel_bias_mps2) std::copy(accel_bias_mps2->data(), accel_bias_mps2->data() + 3, ba);

  RightQuaternionManifold manifold;
  CostStorage storage;  // outlives the problem
  ceres::Problem problem(CostStorage::problem_options());
  HoldBlocks rotation_part, translation_part;  // the two hold blocks step 1 and step 2 add
  std::vector<GlobalBlock> global;
  auto add = [&](double* block, int size, const std::string& prefix, std::vector<std::string> suffixes, double*& slot) {
    if (!has(prefix + suffixes.front())) return;
    if (size == 4) problem.AddParameterBlock(block, 4, &manifold);
    else problem.AddParameterBlock(block, size);
    slot = block;
    for (auto& s : suffixes) s = prefix + s;
    global.push_back({block, suffixes});
  };
  const std::vector<std::string> xyz = {".x", ".y", ".z"};
  add(q, 4, "rotation", xyz, rotation_part.q_imu_cam);
  add(bg, 3, "gyro_bias", xyz, rotation_part.gyro_bias);
  add(off, 1, "time_offset_s", {""}, rotation_part.time_offset);
  if (p_imu_cam_m) add(p, 3, "translation_m", xyz, translation_part.p_imu_cam);
  if (accel_bias_mps2) add(ba, 3, "accel_bias_mps2", xyz, translation_part.accel_bias);
  add_hold_prior(problem, storage, spec, rotation_part);
  add_hold_prior(problem, storage, spec, translation_part);
  if (problem.NumResidualBlocks() == 0) return out;

  const Information own = information_at_solution(problem, global);
  for (size_t i = 0; i < own.names.size(); ++i)
    for (size_t j = 0; j < own.names.size(); ++j)
      out.H(index[own.names[i]], index[own.names[j]]) =
          own.H(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  out.weighted_sum_sq = own.weighted_sum_sq;
  out.num_residuals = own.num_residuals;
  return out;
}

}  // namespace camimu
