// Internal stages of simulate(): the IMU stream and the camera trajectory, each with its own
// random stream so that changing one noise setting never changes the other stream.
#pragma once
#include <cstdint>
#include <random>

#include "camimu/core/types.hpp"
#include "camimu/sim/simulate.hpp"

namespace camimu::sim::detail {

// Independent, reproducible random streams: seed_seq{seed, stream}.
enum class Stream : uint64_t { imu_noise = 1, imu_bias_walk = 2, pose_noise = 3, outliers = 4, drops = 5 };
std::mt19937_64 make_rng(uint64_t seed, Stream stream);

// One standard-normal 3-vector.
Eigen::Vector3d normal3(std::mt19937_64& rng, std::normal_distribution<double>& n01);

// Fills imu, truth.gyro_bias_radps, truth.accel_bias_mps2, truth.dropped_imu_samples.
ImuSeries generate_imu(const SimConfig& config, Truth& truth);

// Fills the trajectory and the trajectory-side truth (extrinsic, offsets, gravity, scale, outliers).
Trajectory generate_trajectory(const SimConfig& config, Truth& truth);

}  // namespace camimu::sim::detail
