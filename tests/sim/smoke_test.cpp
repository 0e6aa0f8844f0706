#include <gtest/gtest.h>
#include "camimu/sim/simulate.hpp"
TEST(SimSmoke, Runs) { auto d = camimu::sim::simulate(camimu::sim::preset("full")); EXPECT_GT(d.imu.samples.size(), 1000u); }
