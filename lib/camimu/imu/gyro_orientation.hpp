// The raw gyro, less a constant bias, integrated to an orientation from the first sample: what
// the alignment's rotation misfit (sync/rotation_misfit.hpp) and step 1's offset scan
// (calib/offset_scan.hpp) compare the camera's rotations with, before any preintegration.
//
// With the midpoint rate of each sample step k -> k + 1 (length dt_k) and the bias b,
//   phi_k = (1/2 (w_k + w_{k+1}) - b) dt_k,   Gamma_0 = I,   Gamma_{k+1} = Gamma_k Exp(phi_k),
// and at constant rate within a step, Gamma(t) = Gamma_k Exp(u phi_k), u = (t - t_k) / dt_k.
//
// The product is formed in `threads` contiguous chunks at once: chunk c from the identity, then
// premultiplied by the product of the chunks before it (one more quaternion product per sample,
// also in chunks). That differs from one running product in rounding only (a few 1e-16 per
// sample, as the running product's own normalisation does); callers compare relative rotations
// Gamma(a)^T Gamma(b). 1 h at 1 kHz: 3.6 M samples, 0.1 s a thread.
//
// Only Gamma_k is stored (32 bytes a sample); times and phi_k are read from the samples, which
// must outlive the result. Steps longer than max_step_ns are gaps: a window across one has no
// gyro rotation (gaps_before).
#pragma once
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "camimu/core/types.hpp"

namespace camimu {

struct GyroOrientation {
  const std::vector<ImuSample>* imu = nullptr;
  Eigen::Vector3d bias_radps = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> gamma;  // Gamma_k at each sample
  std::vector<size_t> gap_steps;          // the steps k -> k + 1 that are gaps, ascending

  size_t size() const { return gamma.size(); }
  int64_t t_ns(size_t k) const { return (*imu)[k].t_ns; }
  Eigen::Vector3d step_phi(size_t k) const;  // phi_k (zero for the last sample)
  size_t gaps_before(size_t k) const;        // gap steps among steps 0 .. k - 1
};

GyroOrientation integrate_gyro_orientation(const std::vector<ImuSample>& imu,
                                           const Eigen::Vector3d& bias_radps = Eigen::Vector3d::Zero(),
                                           int64_t max_step_ns = INT64_MAX, int threads = 1);

}  // namespace camimu
