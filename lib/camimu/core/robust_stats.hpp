// Small robust statistics shared by the stages that judge data by its own scatter.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace camimu {

// The median (the upper one for an even count); 0 for an empty vector.
double median(std::vector<double> values);

// Robust per-axis variance of zero-mean 3-vectors: the mean over the three axes of
// (1.4826 median|v_axis|)^2, the Gaussian-consistent MAD about zero.
double robust_axis_variance(const std::vector<Eigen::Vector3d>& v);

}  // namespace camimu
