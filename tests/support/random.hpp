// Seeded random draws shared by the math unit tests.
#pragma once
#include <Eigen/Core>
#include <random>

namespace camimu::test {

// scale * N(0, I_3).
inline Eigen::Vector3d random_vec(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  return scale * Eigen::Vector3d(n(rng), n(rng), n(rng));
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace camimu::test
