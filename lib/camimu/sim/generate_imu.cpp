// IMU stream: ideal readings from body_state plus bias, random walk, white noise, clipping, gaps.
#include <algorithm>
#include <cmath>

#include "camimu/sim/body_state.hpp"
#include "camimu/sim/generate.hpp"

namespace camimu::sim::detail {

std::mt19937_64 make_rng(uint64_t seed, Stream stream) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), static_cast<uint32_t>(stream)};
  return std::mt19937_64(seq);
}

Eigen::Vector3d normal3(std::mt19937_64& rng, std::normal_distribution<double>& n01) {
  const double x = n01(rng), y = n01(rng), z = n01(rng);
  return Eigen::Vector3d(x, y, z);
}

namespace {
Eigen::Vector3d clip(const Eigen::Vector3d& v, double limit) {
  if (limit <= 0.0) return v;
  return v.cwiseMax(-limit).cwiseMin(limit);
}

bool in_gap(const SimConfig& c, double t_s) {
  for (const auto& g : c.imu.gaps)
    if (t_s >= g.start_s && t_s < g.start_s + g.duration_s) return true;
  return false;
}
}  // namespace

// Sample k at t_k = start_ns + round(k * 1e9 / rate_hz), k = 0 .. floor(duration_s * rate_hz).
//   gyro_k  = omega(t_k) + b_g,k + sigma_g n,   sigma_g = gyro density * sqrt(rate_hz)
//   accel_k = f(t_k)     + b_a,k + sigma_a n,   sigma_a = accel density * sqrt(rate_hz)
//   b_k+1   = b_k + walk density * sqrt(dt) n   (b_0 = the configured constant bias)
// Every sample draws its noise, dropped or not, so gaps do not change the other samples.
ImuSeries generate_imu(const SimConfig& c, Truth& truth) {
  const auto& ic = c.imu;
  const double dt_s = 1.0 / ic.rate_hz;
  const int64_t count = static_cast<int64_t>(std::floor(c.duration_s * ic.rate_hz + 1e-9)) + 1;
  const double sigma_g = ic.gyro_noise_density_radps_sqrthz * std::sqrt(ic.rate_hz);
  const double sigma_a = ic.accel_noise_density_mps2_sqrthz * std::sqrt(ic.rate_hz);
  const double walk_g = ic.gyro_random_walk_radps2_sqrthz * std::sqrt(dt_s);
  const double walk_a = ic.accel_random_walk_mps3_sqrthz * std::sqrt(dt_s);

  std::mt19937_64 noise_rng = make_rng(c.seed, Stream::imu_noise);
  std::mt19937_64 walk_rng = make_rng(c.seed, Stream::imu_bias_walk);
  std::normal_distribution<double> n01(0.0, 1.0), w01(0.0, 1.0);

  ImuSeries out;
  out.path = "simulated";
  out.samples.reserve(static_cast<size_t>(count));
  Eigen::Vector3d b_g = ic.gyro_bias_radps, b_a = ic.accel_bias_mps2;
  Eigen::Vector3d sum_b_g = Eigen::Vector3d::Zero(), sum_b_a = Eigen::Vector3d::Zero();
  bool gap_open = false;
  int64_t gap_start_ns = 0;
  size_t dropped = 0;

  for (int64_t k = 0; k < count; ++k) {
    const int64_t offset_ns = static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e9 / ic.rate_hz));
    const double t_s = static_cast<double>(offset_ns) * 1e-9;
    const BodyState s = body_state(c, t_s);
    const Eigen::Vector3d n_g = normal3(noise_rng, n01);
    const Eigen::Vector3d n_a = normal3(noise_rng, n01);

    ImuSample sample;
    sample.t_ns = ic.start_ns + offset_ns;
    sample.gyro_radps = clip(ic.gyro_matrix * s.omega_imu_radps + b_g + sigma_g * n_g, ic.gyro_saturation_radps);
    sample.accel_mps2 =
        clip(ic.accel_matrix * s.specific_force_imu_mps2 + b_a + sigma_a * n_a, ic.accel_saturation_mps2);
    sum_b_g += b_g;
    sum_b_a += b_a;
    if (walk_g > 0.0) b_g += walk_g * normal3(walk_rng, w01);
    if (walk_a > 0.0) b_a += walk_a * normal3(walk_rng, w01);

    if (in_gap(c, t_s)) {
      if (!gap_open && !out.samples.empty()) gap_start_ns = out.samples.back().t_ns;
      gap_open = !out.samples.empty() || gap_open;
      ++dropped;
      continue;
    }
    if (gap_open) {
      // line: 1-based line of the sample after the gap in imu.csv (line 1 is the header).
      out.gaps.push_back({gap_start_ns, sample.t_ns, out.samples.size() + 2});
      gap_open = false;
    }
    out.samples.push_back(sample);
  }
  // Truth bias: the constant, or with a random walk its mean over the run.
  truth.gyro_bias_radps = walk_g > 0.0 ? Eigen::Vector3d(sum_b_g / static_cast<double>(count)) : ic.gyro_bias_radps;
  truth.accel_bias_mps2 = walk_a > 0.0 ? Eigen::Vector3d(sum_b_a / static_cast<double>(count)) : ic.accel_bias_mps2;
  truth.dropped_imu_samples = dropped;
  return out;
}

}  // namespace camimu::sim::detail
