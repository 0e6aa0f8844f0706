#include "camimu/calib/clock_drift_hold.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "camimu/core/result.hpp"
#include "camimu/core/symmetric_eigen.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

constexpr const char* kDrift = "clock_drift_ppm";

Eigen::Index index_of(const Information& info, const std::string& name) {
  const auto it = std::find(info.names.begin(), info.names.end(), name);
  return it == info.names.end() ? -1 : static_cast<Eigen::Index>(it - info.names.begin());
}

// The indices 0..n-1 without k.
std::vector<Eigen::Index> all_but(Eigen::Index n, Eigen::Index k) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < n; ++i)
    if (i != k) keep.push_back(i);
  return keep;
}

// `info` without the row and column k.
void drop(Information& info, Eigen::Index k) {
  if (k < 0) return;
  const Eigen::Index n = static_cast<Eigen::Index>(info.names.size());
  const std::vector<Eigen::Index> keep = all_but(n, k);
  info.H = Eigen::MatrixXd(info.H(keep, keep));
  if (info.gradient.size() == n) info.gradient = Eigen::VectorXd(info.gradient(keep));
  info.names.erase(info.names.begin() + k);
  info.num_parameters = std::max(0, info.num_parameters - 1);
}

}  // namespace

double step1_sigma(const Step1Result& s1, const std::string& name) {
  const Information& info = s1.information;
  const Eigen::Index k = index_of(info, name);
  if (k < 0) return 0;
  const SymmetricEigen eig = symmetric_eigen(info.H);
  const double lam_max = std::max(eig.values.maxCoeff(), 1e-300);
  double var = 0;
  for (Eigen::Index i = 0; i < info.H.rows(); ++i) {
    const double lam = eig.values(i), v = eig.vectors(k, i);
    if (lam <= 1e-12 * lam_max) {
      if (std::abs(v) > 1e-6) return 0;  // the drift lies along a singular direction
      continue;
    }
    var += v * v / lam;
  }
  const auto tau = s1.correlation_time.find(name);
  const double inflate = tau == s1.correlation_time.end() ? 1.0 : std::max(1.0, tau->second);
  return std::sqrt(var * inflate);
}

void hold_clock_drift_at_zero(Step1Result& s1) {
  Information& info = s1.information;
  const Eigen::Index k = index_of(info, kDrift);
  if (k < 0) return;
  const std::vector<Eigen::Index> o = all_but(info.H.rows(), k);
  const Eigen::MatrixXd H_oo = info.H(o, o);
  const Eigen::VectorXd H_ok = info.H(o, k);
  // Delta_o = H_oo^-1 H_o,kappa kappa^ (header); a pseudo-inverse where H_oo is singular.
  const Eigen::VectorXd d = scaled_pseudo_inverse(H_oo) * (H_ok * s1.state.clock_drift_ppm);
  Eigen::Vector3d dphi = Eigen::Vector3d::Zero();
  for (size_t a = 0; a < o.size(); ++a) {
    const std::string& name = info.names[static_cast<size_t>(o[a])];
    const double v = d(static_cast<Eigen::Index>(a));
    const int axis = name.back() - 'x';
    const ParameterGroup g = parameter_group(name);
    if (g == ParameterGroup::rotation) dphi(axis) = v;
    else if (g == ParameterGroup::gyro_bias) s1.state.gyro_bias_radps(axis) += v;
    else if (g == ParameterGroup::time_offset) s1.state.time_offset_s += v;
  }
  s1.state.q_imu_cam = (s1.state.q_imu_cam * Eigen::Quaterniond(lie::exp(dphi))).normalized();
  s1.state.clock_drift_ppm = 0;
  drop(info, k);
  drop(s1.predicted_information, index_of(s1.predicted_information, kDrift));
  s1.correlation_time.erase(kDrift);
}

}  // namespace camimu
