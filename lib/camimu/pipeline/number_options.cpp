#include "camimu/pipeline/number_options.hpp"

namespace camimu {

const std::array<NumberOption, 7> kNumberOptions = {{
    {"time_offset", "search_window_s", "--time-offset-window",
     "Search only +- seconds around the stamps' alignment (default: every shift that leaves a third of the shorter "
     "stream in common)",
     [](CalibrateConfig& c, double v) { c.alignment.search_window_s = v; },
     [](const CalibrateConfig& c) -> std::optional<double> { return c.alignment.search_window_s; },
     "must be > 0 (leave it out to search the whole overlap)"},
    {"time_offset", "initial_s", "--initial-time-offset", "Start the solve from this offset [s]",
     [](CalibrateConfig& c, double v) { c.solver.initial_time_offset_s = v; },
     [](const CalibrateConfig& c) { return c.solver.initial_time_offset_s; }, nullptr},
    {"trajectory", "rotation_noise_deg", "--rotation-noise-deg", "Camera orientation noise per pose [deg]",
     [](CalibrateConfig& c, double v) { c.solver.rotation_noise_deg = v; },
     [](const CalibrateConfig& c) -> std::optional<double> { return c.solver.rotation_noise_deg; }, nullptr},
    {"trajectory", "position_noise_m", "--position-noise-m", "Camera position noise per pose [m]",
     [](CalibrateConfig& c, double v) { c.solver.position_noise_m = v; },
     [](const CalibrateConfig& c) -> std::optional<double> { return c.solver.position_noise_m; }, nullptr},
    {"imu", "gyro_noise_density_radps_sqrthz", "--gyro-noise-density", "Gyro white noise [rad/s/sqrt(Hz)]",
     [](CalibrateConfig& c, double v) { c.solver.imu_noise.gyro_noise_density_radps_sqrthz = v; },
     [](const CalibrateConfig& c) -> std::optional<double> {
       return c.solver.imu_noise.gyro_noise_density_radps_sqrthz;
     },
     nullptr},
    {"imu", "accel_noise_density_mps2_sqrthz", "--accel-noise-density", "Accelerometer white noise [m/s^2/sqrt(Hz)]",
     [](CalibrateConfig& c, double v) {
       c.solver.imu_noise.accel_noise_density_mps2_sqrthz = v;
       c.accel_noise_density_given = true;
     },
     [](const CalibrateConfig& c) -> std::optional<double> {
       return c.solver.imu_noise.accel_noise_density_mps2_sqrthz;
     },
     nullptr},
    {"gravity", "norm_mps2", "--gravity-norm", "Gravity magnitude [m/s^2] (default 9.81)",
     [](CalibrateConfig& c, double v) { c.solver.gravity_norm_mps2 = v; },
     [](const CalibrateConfig& c) -> std::optional<double> { return c.solver.gravity_norm_mps2; }, nullptr},
}};

std::string number_key(const NumberOption& o) { return std::string(o.yaml_map) + "." + o.key; }

}  // namespace camimu
