// Tests of the readings ranking (pipeline/readings.hpp) behind `camimu inspect` and calibrate's
// refusal: for every wrong-convention variant of a real recording, written to a file the way a
// user's tool would have written it and read with the documented (now wrong) format, the best
// reading must be the one that undoes the mistake, and its config lines must say how. The files
// read as documented must rank first. The bundled sample runs everywhere; the shared EuRoC,
// TUM-VI and phone recordings when ../shared is present.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/imu_streams.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/pipeline/readings.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

namespace fs = std::filesystem;

using test::Quiet;

bool has_line(const Reading& r, const std::string& text) {
  for (const std::string& l : r.config_lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

std::string describe(const ReadingReport& rep) {
  std::string s;
  for (size_t k = 0; k < rep.ranked.size() && k < 20; ++k) {
    const Reading& r = rep.ranked[k];
    char buf[96];
    std::snprintf(buf, sizeof buf, "  %zu: rot %.4f %s, scale/sigma %.1f: ", k + 1, r.rotation_residual_ratio,
                  r.rotation_agrees ? "agrees" : "disagrees", r.scale_significance.value_or(NAN));
    s += buf + r.what + "\n";
  }
  return s;
}

// A trajectory T_world_cam written as TUM text with each pose passed through `write`, which
// returns the 7 numbers after the stamp (the layout of the user's tool).
std::string tum_variant(const std::vector<StampedPose>& poses, double max_s,
                        const std::function<std::array<double, 7>(const StampedPose&)>& write) {
  std::string text;
  char buf[256];
  for (const StampedPose& p : poses) {
    if (1e-9 * static_cast<double>(p.t_ns - poses.front().t_ns) > max_s) break;
    const std::array<double, 7> v = write(p);
    std::snprintf(buf, sizeof buf, "%.9f %.9f %.9f %.9f %.12f %.12f %.12f %.12f\n", 1e-9 * static_cast<double>(p.t_ns),
                  v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
    text += buf;
  }
  return text;
}

std::array<double, 7> as_tum(const StampedPose& p) {
  const Eigen::Quaterniond& q = p.q_world_cam;
  return {p.p_world_cam.x(), p.p_world_cam.y(), p.p_world_cam.z(), q.x(), q.y(), q.z(), q.w()};
}
std::array<double, 7> w_first(const StampedPose& p) {
  const Eigen::Quaterniond& q = p.q_world_cam;
  return {p.p_world_cam.x(), p.p_world_cam.y(), p.p_world_cam.z(), q.w(), q.x(), q.y(), q.z()};
}
std::array<double, 7> rotation_inverted(const StampedPose& p) {  // R_cam_world, camera centre
  const Eigen::Quaterniond q = p.q_world_cam.conjugate();
  return {p.p_world_cam.x(), p.p_world_cam.y(), p.p_world_cam.z(), q.x(), q.y(), q.z(), q.w()};
}
std::array<double, 7> pose_inverted(const StampedPose& p) {  // T_cam_world
  const Eigen::Quaterniond q = p.q_world_cam.conjugate();
  const Eigen::Vector3d t = -(q * p.p_world_cam);
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}
std::array<double, 7> translation_not_centre(const StampedPose& p) {  // R_world_cam, t_cam_world
  const Eigen::Vector3d t = -(p.q_world_cam.conjugate() * p.p_world_cam);
  const Eigen::Quaterniond& q = p.q_world_cam;
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

struct Variant {
  const char* name;
  std::function<std::array<double, 7>(const StampedPose&)> write;
  const char* best_what;  // expected in the best reading's description
  const char* best_line;  // expected among its config lines ("" for the reading as given)
};

// The table as inspect prints it: agreeing readings first; below the front group the position
// fit ranks (agreeing, within 1.5x of the best), the rotation residuals rise with the rank, and
// no reading offers the unit the file was read in ("gyro in rad/s (as read: deg/s)" for a file
// read in rad/s; issue 29).
void check_table_order(const ReadingReport& rep) {
  const double best = rep.ranked.empty() ? 0 : rep.ranked.front().rotation_residual_ratio;
  double prev = -1;
  bool seen_disagreeing = false;
  for (const Reading& r : rep.ranked) {
    if (!r.rotation_agrees) seen_disagreeing = true;
    EXPECT_FALSE(seen_disagreeing && r.rotation_agrees) << describe(rep);
    EXPECT_EQ(r.what.find("gyro in rad/s (as read: deg/s)"), std::string::npos) << describe(rep);
    if (r.rotation_agrees && r.rotation_residual_ratio <= 1.5 * best) continue;  // the position fit ranks these
    if (std::isfinite(r.rotation_residual_ratio)) {
      EXPECT_GE(r.rotation_residual_ratio, prev) << describe(rep);
      prev = r.rotation_residual_ratio;
    }
  }
}

// Writes each variant of (imu_path's IMU, poses) as a TUM file, reads it as TUM and ranks.
void check_variants(const std::string& tag, const CalibrateConfig& base, const std::vector<StampedPose>& poses,
                    double max_s, const std::vector<Variant>& variants) {
  const Quiet quiet;
  const std::string dir = test::make_temp_dir(tag);
  const ImuSeries imu = read_imu_csv(base.imu_path, base.imu_format);
  for (const Variant& v : variants) {
    SCOPED_TRACE(tag + " " + v.name);
    const std::string path = dir + "/" + v.name + ".tum";
    std::ofstream(path) << tum_variant(poses, max_s, v.write);
    CalibrateConfig c = base;
    c.trajectory_path = path;
    set_trajectory_format("tum", c);
    c.trajectory_format = TrajectoryFormat{};
    const Trajectory traj = read_trajectory(path, c.trajectory_format);
    const ReadingReport rep = rank_readings(imu, traj, c, true);
    ASSERT_FALSE(rep.ranked.empty());
    check_table_order(rep);
    const Reading& best = rep.ranked.front();
    EXPECT_TRUE(best.rotation_agrees) << describe(rep);
    EXPECT_NE(best.what.find(v.best_what), std::string::npos) << describe(rep);
    if (*v.best_line == '\0') {
      EXPECT_TRUE(best.as_configured) << describe(rep);
      EXPECT_TRUE(rep.configured_is_best);
    } else {
      EXPECT_TRUE(has_line(best, v.best_line)) << describe(rep);
      EXPECT_FALSE(rep.configured_is_best);
    }
  }
}

const std::vector<Variant>& pose_variants() {
  static const std::vector<Variant> v = {
      {"as_documented", as_tum, "quaternion x-first, R_world_cam, position = camera centre", ""},
      {"w_first", w_first, "quaternion w-first, R_world_cam, position = camera centre",
       "quaternion_wxyz: [4, 5, 6, 7]"},
      {"rotation_inverted", rotation_inverted, "R_cam_world, position = camera centre",
       "trajectory.rotation: R_cam_world"},
      {"pose_inverted", pose_inverted, "R_cam_world, position = translation of T_cam_world",
       "trajectory.position: t_cam_world"},
      {"translation_not_centre", translation_not_centre, "R_world_cam, position = translation of T_cam_world",
       "trajectory.position: t_cam_world"},
  };
  return v;
}

void check_imu_variants(const CalibrateConfig& base, const ImuSeries& imu, const Trajectory& traj);

TEST(Readings, BundledSampleVariantsNameTheirFix) {
  const CalibrateConfig base = load_calibrate_config(test::source_dir() + "/data/calibrate.yaml");
  const Trajectory traj = read_trajectory(base.trajectory_path, base.trajectory_format);
  check_variants("readings_sample", base, traj.poses, 1e9, pose_variants());
}

TEST(Readings, EurocGroundTruthVariantsNameTheirFix) {
  if (test::shared_euroc_dir().empty()) GTEST_SKIP() << "../shared EuRoC data absent";
  CalibrateConfig base;
  const fs::path dir = fs::path(test::shared_euroc_dir()) / "MH_01_easy";
  base.imu_path = (dir / "mav0" / "imu0" / "data.csv").string();
  const Trajectory traj = read_trajectory((dir / "cam0_groundtruth.tum").string(), TrajectoryFormat{});
  // The first 60 s: the same motion kinds as the whole file at a third of the time.
  check_variants("readings_mh01", base, traj.poses, 60, pose_variants());
}

TEST(Readings, TumviMocapVariantsNameTheirFix) {
  if (test::shared_euroc_dir().empty()) GTEST_SKIP() << "../shared data absent";
  const fs::path dir = fs::path(test::shared_euroc_dir()).parent_path() / "tumvi" / "room1";
  CalibrateConfig base;
  base.imu_path = (dir / "imu0.csv").string();
  TrajectoryFormat euroc;
  euroc.kind = TrajectoryFormat::Kind::euroc_csv;
  const Trajectory traj = read_trajectory((dir / "gt_imu.csv").string(), euroc);
  // 30 s of 120 Hz mocap (a full solve per position reading costs ~0.4 s here), every variant.
  check_variants("readings_tumvi", base, traj.poses, 30, pose_variants());
  CalibrateConfig as_read = base;
  as_read.trajectory_format = euroc;
  check_imu_variants(as_read, read_imu_csv(base.imu_path, base.imu_format), traj);
}

// The IMU misreadings: the IMU rewritten in the wrong unit or order, read as documented.
void check_imu_variants(const CalibrateConfig& base, const ImuSeries& imu, const Trajectory& traj) {
  const Quiet quiet;
  struct ImuVariant {
    const char* name;
    std::function<ImuSample(ImuSample)> change;
    const char* best_what;
    const char* best_line;
  };
  const double deg = 180 / M_PI;
  const std::vector<ImuVariant> variants = {
      {"degps",
       [deg](ImuSample s) {
         s.gyro_radps *= deg;
         return s;
       },
       "gyro in deg/s", "imu.gyro_unit: degps"},
      {"swapped",
       [](ImuSample s) {
         std::swap(s.gyro_radps, s.accel_mps2);
         return s;
       },
       "columns swapped", "gyro: [4, 5, 6], accel: [1, 2, 3]"},
      {"us",
       [](ImuSample s) {
         s.t_ns /= 1000;
         return s;
       },
       "IMU stamps in us", "imu.time_unit: us"},
      {"g",
       [](ImuSample s) {
         s.accel_mps2 /= 9.80665;
         return s;
       },
       "accelerometer in g", "imu.accel_unit: g"},
  };
  for (const ImuVariant& v : variants) {
    SCOPED_TRACE(v.name);
    ImuSeries m = imu;
    for (ImuSample& s : m.samples) s = v.change(s);
    const ReadingReport rep = rank_readings(m, traj, base, false);
    ASSERT_FALSE(rep.ranked.empty());
    const Reading& best = rep.ranked.front();
    EXPECT_NE(best.what.find(v.best_what), std::string::npos) << describe(rep);
    EXPECT_TRUE(has_line(best, v.best_line)) << describe(rep);
    EXPECT_FALSE(rep.configured_is_best);
    // The accelerometer's units are judged as the best reading reads the IMU: swapped back, the
    // accelerometer is in m/s^2 (before, the gyro's |w| as read suggested g; issue 29).
    if (std::string(v.name) != "g") {
      EXPECT_FALSE(has_line(best, "accel_unit")) << describe(rep);
    }
    check_table_order(rep);
  }
}

// The bundled sample's positions written in millimetres and read as metres (scale fixed): the
// unit finding is a field of the report, so calibrate's refusal does not depend on how the note
// is worded (the note says the same after "scale: ").
TEST(Readings, MillimetrePositionsGiveTheScaleAdvice) {
  const Quiet quiet;
  const CalibrateConfig base = load_calibrate_config(test::source_dir() + "/data/calibrate.yaml");
  const ImuSeries imu = read_imu_csv(base.imu_path, base.imu_format);
  const Trajectory given = read_trajectory(base.trajectory_path, base.trajectory_format);
  const std::string path = test::make_temp_dir("readings_mm") + "/mm.tum";
  std::ofstream(path) << tum_variant(given.poses, 1e9, [](const StampedPose& p) {
    std::array<double, 7> v = as_tum(p);
    for (int i = 0; i < 3; ++i) v[i] *= 1000.0;
    return v;
  });
  CalibrateConfig c = base;
  c.trajectory_path = path;
  set_trajectory_format("tum", c);
  c.trajectory_format = TrajectoryFormat{};
  const Trajectory traj = read_trajectory(path, c.trajectory_format);
  const ReadingReport rep = rank_readings(imu, traj, c, true);
  EXPECT_NE(rep.scale_advice.find("positions not in metres (millimetres?)"), std::string::npos) << describe(rep);
  EXPECT_NE(rep.scale_advice.find("--scale free"), std::string::npos) << rep.scale_advice;
  EXPECT_NE(std::find(rep.notes.begin(), rep.notes.end(), "scale: " + rep.scale_advice), rep.notes.end());
  EXPECT_EQ(scale_unit_advice(imu, traj, c), rep.scale_advice);
  EXPECT_FALSE(rep.configured_is_best);
}

// On the bundled sample (EuRoC V1_01's IMU with OpenVINS poses).
TEST(Readings, ImuVariantsNameTheirFix) {
  const CalibrateConfig base = load_calibrate_config(test::source_dir() + "/data/calibrate.yaml");
  check_imu_variants(base, read_imu_csv(base.imu_path, base.imu_format),
                     read_trajectory(base.trajectory_path, base.trajectory_format));
}

// The phone's SfM poses (t[ns] x y z qw qx qy qz; R_cam_world and the camera centre) read as
// `inspect` guesses them (generic, x-first like TUM): the reading that fits is named.
TEST(Readings, PhonePosesRankTheirConventionFirst) {
  if (test::shared_euroc_dir().empty()) GTEST_SKIP() << "../shared data absent";
  const Quiet quiet;
  const fs::path dir = fs::path(test::shared_euroc_dir()).parent_path() / "phone" / "D1";
  CalibrateConfig c;
  c.gyro_path = (dir / "gyroscope.txt").string();
  c.accel_path = (dir / "accelerometer.txt").string();
  c.trajectory_path = (dir / "poses.txt").string();
  set_trajectory_format("generic", c);
  c.trajectory_format.time_unit = TimeUnit::ns;
  const ImuSeries imu = read_imu_streams(c.gyro_path, c.accel_path, c.imu_format);
  const Trajectory traj = read_trajectory(c.trajectory_path, c.trajectory_format);
  const ReadingReport rep = rank_readings(imu, traj, c, true);
  ASSERT_FALSE(rep.ranked.empty());
  const Reading& best = rep.ranked.front();
  EXPECT_NE(best.what.find("quaternion w-first, R_cam_world, position = camera centre"), std::string::npos)
      << describe(rep);
  EXPECT_TRUE(has_line(best, "quaternion_wxyz: [4, 5, 6, 7]")) << describe(rep);
  EXPECT_TRUE(has_line(best, "trajectory.rotation: R_cam_world")) << describe(rep);
  // The rotation-equivalent reading as given is separated by the scale's significance (measured
  // 95 against 15).
  ASSERT_TRUE(best.scale_significance.has_value());
  EXPECT_GT(*best.scale_significance, 3 * rep.ranked[1].scale_significance.value_or(0)) << describe(rep);
}

}  // namespace
}  // namespace camimu
