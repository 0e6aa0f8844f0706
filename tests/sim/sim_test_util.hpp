// Helpers shared by the sim tests.
#pragma once
#include "camimu/sim/sim_config.hpp"

namespace camimu::sim::test {

// A preset with every noise source, bias and offset off.
inline SimConfig noise_free(const std::string& name, double duration_s = 10.0) {
  SimConfig c = preset(name);
  c.duration_s = duration_s;
  c.imu.gyro_noise_density_radps_sqrthz = 0.0;
  c.imu.accel_noise_density_mps2_sqrthz = 0.0;
  c.imu.gyro_random_walk_radps2_sqrthz = 0.0;
  c.imu.accel_random_walk_mps3_sqrthz = 0.0;
  c.imu.gyro_bias_radps.setZero();
  c.imu.accel_bias_mps2.setZero();
  c.camera.rotation_noise_deg = 0.0;
  c.camera.position_noise_m = 0.0;
  return c;
}

}  // namespace camimu::sim::test
