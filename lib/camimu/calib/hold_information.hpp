// The information a hold prior (calib/hold_prior.hpp) adds at a solution, without Ceres in the
// interface, for the analysis that takes it out again (analysis/held_prior.hpp).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "camimu/calib/hold_spec.hpp"
#include "camimu/calib/information.hpp"
#include "camimu/calib/step1_state.hpp"

namespace camimu {

// Information of the hold prior alone at the solution, over `names` (zero outside the held
// blocks): the same HoldCost the solves add (calib/hold_prior.hpp, one block for rotation, gyro
// bias and offset, one for translation and accelerometer bias, as step 1 and step 2 add them),
// evaluated at the solved values. p_imu_cam_m / accel_bias_mps2 may be null (not estimated).
Information hold_information(const HoldSpec& spec, const Step1State& state, const Eigen::Vector3d* p_imu_cam_m,
                             const Eigen::Vector3d* accel_bias_mps2, const std::vector<std::string>& names);

}  // namespace camimu
