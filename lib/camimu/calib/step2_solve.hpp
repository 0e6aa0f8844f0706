// The stages of solve_step2 (step2.hpp) over one working state:
//   init      linear initialisation, the rows' length, parameter blocks, velocities (step2_init.cpp)
//   round     one solve over the reduced problem, then re-preintegration / re-weighting (step2_round.cpp)
//   length check  step 2 again at the neighbouring row lengths, beside finalise (step2_length_check.cpp)
//   finalise  information, correlation times, residual statistics at the solution (step2_finalise.cpp)
//   held gyro scale  what the gyro's scale, held at 1, may cost each estimate, after the length
//             check (step2_intrinsics.hpp held_gyro_scale_sensitivity)
// Internal to calib: solve_step2 is the only caller.
#pragma once
#include <ceres/solver.h>
#include <ceres/sphere_manifold.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "camimu/calib/compressed_cost.hpp"
#include "camimu/calib/cost_storage.hpp"
#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/calib/rotation_normal_equations.hpp"
#include "camimu/calib/step2.hpp"
#include "camimu/calib/velocity_elimination.hpp"

namespace camimu {

// At most this many interleaved chains of rows: their rows share the IMU samples, so more chains
// add little independent information while each one costs a full pass of preintegration over the
// IMU (1 h at 1 kHz with 13-pose rows: 7.5 s of step 2 with all 13 chains).
constexpr size_t kMaxStep2Chains = 4;

// Stage times at debug level: each lap logs the time since the previous one.
struct Step2Clock {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last = start;
  void lap(const char* what);
  double total_s() const;
};

// Everything the stages share. The Ceres problems and the velocity elimination hold pointers into
// the parameter blocks, so a Step2Solve is built in place and never copied or moved.
struct Step2Solve {
  Step2Solve(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses, const Step1Result& step1,
             const SolverOptions& configured);
  Step2Solve(const Step2Solve&) = delete;
  Step2Solve& operator=(const Step2Solve&) = delete;

  const std::vector<ImuSample>& imu;
  const std::vector<StampedPose>& poses;
  const Step1Result& step1;
  SolverOptions options;  // configured, with step 1's rotation variance component; translation's re-estimated
  double G = 0;           // |g|, options.gravity_norm_mps2
  Step1State lin;         // the preintegration's linearisation point
  Step2Clock clock;

  // Consecutive intervals (accel terms): the linear start, the interval choice, the joint
  // refinement's rotation rows and, with stride 1, the translation rows.
  IntervalSet consecutive;
  IntervalSet strided;                  // the translation rows over `stride` poses when stride > 1
  size_t stride = 1, chains = 1;        // the rows' pose steps and interleaved chains
  bool compose = false;                 // rows over stride > 1 poses composed, not integrated (strided_rows)
  std::vector<TranslationInterval> iv;  // the translation rows, over set()

  // Parameter blocks (q as x, y, z, w; u = g / |g|) and the velocity per pose.
  double q[4] = {0, 0, 0, 1}, bg[3] = {0, 0, 0}, off[1] = {0}, drift[1] = {0}, log_scale[1] = {0};
  Eigen::Vector3d u = Eigen::Vector3d::Zero(), p_bc = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  Eigen::Vector3d ta = Eigen::Vector3d::Ones();      // accelerometer scale correction t_a (1 = none)
  Eigen::Vector3d ma = Eigen::Vector3d::Zero();      // its lower off-diagonal entries (T_yx, T_zx, T_zy)
  Eigen::Matrix3d tg = Eigen::Matrix3d::Identity();  // gyro correction T_g (true rate = T_g (w - b_g))
  std::vector<Eigen::Vector3d> v;
  bool robust = false;  // the robust loss in problems built from here on
  RightQuaternionManifold q_manifold;
  ceres::SphereManifold<3> sphere;

  IntervalSet& set() { return stride > 1 ? strided : consecutive; }
  // The rows over `stride` poses at lin, composed from `consecutive` or integrated again (compose).
  IntervalSet strided_rows() const;
  const IntervalSet& set() const { return stride > 1 ? strided : consecutive; }
  IntervalSet& rot() { return consecutive; }
  Step2Blocks blocks() {
    return Step2Blocks{q, bg, u.data(), log_scale, p_bc.data(), ba.data(), ta.data(), ma.data(), tg.data()};
  }
};

// init: everything up to the first solve, including the "before" residual statistics in `out`.
void init_step2(Step2Solve& s, Step2Result& out);

// round: one solve (least squares for round 0, robust after); false once nothing moved or was
// re-weighted after the first round (stop).
bool solve_step2_round(Step2Solve& s, int round, Step2Result& out);

// finalise: state, information (measured and IMU-predicted), correlation times and the "after"
// residual statistics at the robust solution. Leaves s.consecutive in place (solve_step2 moves it
// into out.intervals once the length check is done with it).
void finalise_step2(Step2Solve& s, Step2Result& out);

// length check: step 2 re-solved at the candidate lengths next to the chosen one (data-driven
// choice only), from the solution, with R_imu_cam, gyro bias and offset held
// (step2_length_check.cpp). It starts from x0, a snapshot of the solution (snapshot_solution),
// works on a state of its own and only reads consecutive.preintegrated and its pose indices, so
// it can run beside the finalise stage.
void snapshot_solution(const Step2Solve& s, Step2Solve& t);
std::vector<NeighbourLength> check_neighbour_lengths(const Step2Solve& x0, const IntervalSet& consecutive,
                                                     const Step2Interval& chosen);
// rotation-noise check (free scale): step 2 at the chosen length, as the length check solves it, three
// times: on the poses as given and with each camera orientation turned by +d_k and -d_k,
// d_k ~ N(0, sigma_rad^2 I) (a fixed seed). Errors in variables move an estimate by about
// E[x(+d) + x(-d)] / 2 - x(0) when the orientation noise's variance doubles, to first order in
// that variance the bias the noise already in the poses gave (antithetic pairs: the terms linear
// in d cancel, so one pair suffices). Not done (done = false) with metric trajectories.
RotationNoiseCheck check_rotation_noise(const Step2Solve& x0, const IntervalSet& consecutive,
                                        const Step2Interval& chosen, double sigma_rad);

// Shared by the stages: Ceres options of a round (robust or least squares); the translation rows'
// variance component re-estimated from their robust scatter (true when it changed by > 5 %); the
// estimated global blocks; the information over them at the solution of a problem over
// `intervals` (with `scores`: one chain's reduced rows for the correlation times).
ceres::Solver::Options round_solver_options(const SolverOptions& options, bool robust);
bool rescale_translation_noise(Step2Solve& s);
std::vector<GlobalBlock> step2_global_blocks(Step2Solve& s);
// Tangent names of the other intrinsics' entries: accel_misalignment.yx|zx|zy (k = 0..2) and
// gyro_matrix.<row><column> for T_g's column-major entry k = 0..8.
std::string accel_misalignment_name(size_t k);
std::string gyro_matrix_name(size_t k);
struct ScoreSeries;
Information information_of(Step2Solve& s, const std::vector<GlobalBlock>& global,
                           const std::vector<TranslationInterval>& intervals, std::vector<Eigen::Vector3d> velocities,
                           ScoreSeries* scores);

// The reduced problem over the globals (velocities eliminated by the callback). Two compressed
// blocks (compressed_cost.hpp): the translation intervals (velocities solved out by the
// elimination) and, for the joint refinement, the rotation intervals s.rot().rotation.
struct Step2Problem {
  CostStorage costs;                                // outlives the problem; holds the losses the sums apply
  std::unique_ptr<ReducedTranslation> elimination;  // 19 columns only with the accelerometer scale
  std::unique_ptr<RotationNormalEquations> rotation;
  std::unique_ptr<EvaluationCallbacks> callbacks;
  std::unique_ptr<ceres::Problem> problem;
};
std::unique_ptr<Step2Problem> build_step2_problem(Step2Solve& s, const std::vector<TranslationInterval>& intervals,
                                                  std::vector<Eigen::Vector3d>* velocities);

// rv, rp: metric residuals of s.iv at the current parameters for statistics; rc (optional): the
// residuals the cost whitens.
void step2_residual_vectors(const Step2Solve& s, std::vector<Eigen::Vector3d>& rv, std::vector<Eigen::Vector3d>& rp,
                            std::vector<Eigen::Matrix<double, 6, 1>>* rc = nullptr);

}  // namespace camimu
