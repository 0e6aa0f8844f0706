// simulate(): validate, then generate the IMU stream and the camera trajectory.
#include "camimu/sim/simulate.hpp"

#include "camimu/core/log.hpp"
#include "camimu/sim/generate.hpp"

namespace camimu::sim {

SimDataset simulate(const SimConfig& config) {
  validate(config);
  SimDataset d;
  d.imu = detail::generate_imu(config, d.truth);
  d.trajectory = detail::generate_trajectory(config, d.truth);
  log::debug("simulate: " + std::to_string(d.imu.samples.size()) + " IMU samples, " +
             std::to_string(d.trajectory.poses.size()) + " poses (preset " + config.motion.preset + ")");
  return d;
}

}  // namespace camimu::sim
