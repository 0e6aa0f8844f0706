// Residual statistics: count, rms, mean, median, p95 and max of residual norms.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "camimu/core/result.hpp"

namespace camimu {

ResidualStats norm_statistics(const std::vector<Eigen::Vector3d>& residuals, double unit_factor = 1.0);
Eigen::Vector3d axis_rms(const std::vector<Eigen::Vector3d>& residuals, double unit_factor = 1.0);

}  // namespace camimu
