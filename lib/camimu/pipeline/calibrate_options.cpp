#include "camimu/pipeline/calibrate_options.hpp"

namespace camimu {

const std::array<NumberOption, 7> kNumberOptions = {{
    {"time_offset", "search_window_s", "--time-offset-window",
     "Search only +- seconds around the stamps' alignment (default: every shift that leaves a third of the shorter "
     "stream in common)",
     [](CalibrateConfig& c, double v) { c.alignment.search_window_s = v; },
     [](const CalibrateConfig& c) -> std::optional<double> { return c.alignment.search_window_s; },
     "must be > 0 (leave it out to search the whole overlap)", "time_offset_search_window_s"},
    {"time_offset", "initial_s", "--initial-time-offset", "Start the solve from this offset [s]",
     [](CalibrateConfig& c, double v) { c.solver.initial_time_offset_s = v; },
     [](const CalibrateConfig& c) { return c.solver.initial_time_offset_s; }, nullptr, nullptr},
    {"trajectory", "rotation_noise_deg", "--rotation-noise-deg", "Camera orientation noise per pose [deg]",
     [](CalibrateConfig& c, double v) { c.solver.rotation_noise_deg = v; },
     [](const CalibrateConfig& c) -> std::optional<double> { return c.solver.rotation_noise_deg; }, nullptr,
     "rotation_noise_deg"},
    {"trajectory", "position_noise_m", "--position-noise-m", "Camera position noise per pose [m]",
     [](CalibrateConfig& c, double v) { c.solver.position_noise_m = v; },
     [](const CalibrateConfig& c) -> std::optional<double> { return c.solver.position_noise_m; }, nullptr,
     "position_noise_m"},
    {"imu", "gyro_noise_density_radps_sqrthz", "--gyro-noise-density", "Gyro white noise [rad/s/sqrt(Hz)]",
     [](CalibrateConfig& c, double v) { c.solver.imu_noise.gyro_noise_density_radps_sqrthz = v; },
     [](const CalibrateConfig& c) -> std::optional<double> {
       return c.solver.imu_noise.gyro_noise_density_radps_sqrthz;
     },
     nullptr, "gyro_noise_density_radps_sqrthz"},
    {"imu", "accel_noise_density_mps2_sqrthz", "--accel-noise-density", "Accelerometer white noise [m/s^2/sqrt(Hz)]",
     [](CalibrateConfig& c, double v) {
       c.solver.imu_noise.accel_noise_density_mps2_sqrthz = v;
       c.accel_noise_density_given = true;
     },
     [](const CalibrateConfig& c) -> std::optional<double> {
       return c.solver.imu_noise.accel_noise_density_mps2_sqrthz;
     },
     nullptr, "accel_noise_density_mps2_sqrthz"},
    {"gravity", "norm_mps2", "--gravity-norm", "Gravity magnitude [m/s^2] (default 9.81)",
     [](CalibrateConfig& c, double v) { c.solver.gravity_norm_mps2 = v; },
     [](const CalibrateConfig& c) -> std::optional<double> { return c.solver.gravity_norm_mps2; }, nullptr,
     "gravity_norm_mps2"},
}};

const std::array<SwitchOption, 8> kSwitchOptions = {{
    {"", "allow_degenerate", "--allow-degenerate",
     "Exit 0 even when a parameter is unobservable (status stays 'degenerate')", true,
     [](CalibrateConfig& c, bool v) { c.allow_degenerate = v; },
     [](const CalibrateConfig& c) { return c.allow_degenerate; }},
    {"time_offset", "fixed", "--fix-time-offset", "Hold time_offset_s at its initial value", true,
     [](CalibrateConfig& c, bool v) { c.solver.fix_time_offset = v; },
     [](const CalibrateConfig& c) { return c.solver.fix_time_offset; }},
    {"extrinsic", "fix_rotation", "--fix-rotation", "Hold R_imu_cam (needs extrinsic.initial_T_imu_cam)", true,
     [](CalibrateConfig& c, bool v) { c.solver.fix_rotation = v; },
     [](const CalibrateConfig& c) { return c.solver.fix_rotation; }},
    {"gyro_bias", "fixed", "--fix-gyro-bias", "Hold the gyro bias at its initial value", true,
     [](CalibrateConfig& c, bool v) { c.solver.fix_gyro_bias = v; },
     [](const CalibrateConfig& c) { return c.solver.fix_gyro_bias; }},
    {"extrinsic", "fix_translation", "--fix-translation", "Hold p_imu_cam at its initial value", true,
     [](CalibrateConfig& c, bool v) { c.solver.fix_translation = v; },
     [](const CalibrateConfig& c) { return c.solver.fix_translation; }},
    {"accel_bias", "fixed", "--fix-accel-bias", "Hold the accelerometer bias at its initial value", true,
     [](CalibrateConfig& c, bool v) { c.solver.fix_accel_bias = v; },
     [](const CalibrateConfig& c) { return c.solver.fix_accel_bias; }},
    {"outputs", "report", "--no-report", "Do not write report.html", false,
     [](CalibrateConfig& c, bool v) { c.report = v; }, [](const CalibrateConfig& c) { return c.report; }},
    {"outputs", "residuals_csv", "--no-residuals-csv", "Do not write residuals.csv", false,
     [](CalibrateConfig& c, bool v) { c.residuals_csv = v; }, [](const CalibrateConfig& c) { return c.residuals_csv; }},
}};

const std::array<ChoiceOption, 4> kChoiceOptions = {{
    {"",
     "estimate",
     "--estimate",
     "full (default) | rotation-only",
     {"full", "rotation-only", nullptr, nullptr},
     [](CalibrateConfig& c, const std::string& w) { c.estimate_full = w == estimate_name(Estimate::full); },
     [](const CalibrateConfig& c) {
       return std::string(estimate_name(c.estimate_full ? Estimate::full : Estimate::rotation_only));
     },
     nullptr},
    {"time_offset",
     "drift",
     "--clock-drift",
     "auto (default): estimate the clock drift where the recording determines it; estimate; fixed (0)",
     {"auto", "estimate", "fixed", nullptr},
     [](CalibrateConfig& c, const std::string& w) { c.clock_drift = parse_drift_mode(w).value_or(c.clock_drift); },
     [](const CalibrateConfig& c) { return std::string(drift_mode_name(c.clock_drift)); },
     "clock_drift"},
    {"imu",
     "intrinsics",
     "--imu-intrinsics",
     "auto (default: the per-axis accelerometer scale where the motion determines it) | scale (per-axis scale of "
     "both sensors) | scale-misalignment (also the accelerometer's axis misalignment and the whole gyro matrix) | "
     "none",
     {"none", "scale", "scale-misalignment", "auto"},
     [](CalibrateConfig& c, const std::string& w) { c.imu_intrinsics = w; },
     [](const CalibrateConfig& c) { return c.imu_intrinsics; },
     "imu_intrinsics"},
    {"solver",
     "loss",
     "--loss",
     "huber (default) | cauchy | none",
     {"huber", "cauchy", "none", nullptr},
     [](CalibrateConfig& c, const std::string& w) { c.solver.loss = robust_loss_from_name(w).value_or(c.solver.loss); },
     [](const CalibrateConfig& c) { return std::string(robust_loss_name(c.solver.loss)); },
     "loss"},
}};

std::string choice_list(const ChoiceOption& o) {
  const std::vector<std::string> words = choice_words(o);
  std::string list;
  for (size_t i = 0; i < words.size(); ++i) list += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  return list;
}

std::string option_key(const char* yaml_map, const char* key) {
  return *yaml_map ? std::string(yaml_map) + "." + key : std::string(key);
}

}  // namespace camimu
