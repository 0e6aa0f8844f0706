#include "camimu/calib/hold_prior.hpp"

#include <map>

#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

struct BlockRef {
  double* ptr = nullptr;
  bool quaternion = false;
  int size = 3;              // tangent size
  std::vector<int> columns;  // columns of spec.names for each tangent dimension
  Eigen::VectorXd hold;      // ambient hold value
};

class HoldCost : public ceres::CostFunction {
 public:
  HoldCost(std::vector<BlockRef> blocks, Eigen::MatrixXd W) : blocks_(std::move(blocks)), W_(std::move(W)) {
    set_num_residuals(static_cast<int>(W_.rows()));
    for (const BlockRef& b : blocks_) mutable_parameter_block_sizes()->push_back(b.quaternion ? 4 : b.size);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    // d: stacked tangent differences in the order of W_'s columns (one block after another).
    Eigen::VectorXd d(W_.cols());
    std::vector<Eigen::Matrix3d> Jr_inv(blocks_.size(), Eigen::Matrix3d::Identity());
    int c = 0;
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const BlockRef& b = blocks_[k];
      if (b.quaternion) {
        const Eigen::Map<const Eigen::Quaterniond> q(parameters[k]);
        const Eigen::Quaterniond q_hold(b.hold(3), b.hold(0), b.hold(1), b.hold(2));
        const Eigen::Vector3d dq = lie::log_q(q_hold.conjugate() * q.normalized());
        d.segment<3>(c) = dq;
        Jr_inv[k] = lie::right_jacobian_inverse(dq);
      } else {
        for (int i = 0; i < b.size; ++i) d(c + i) = parameters[k][i] - b.hold(i);
      }
      c += b.size;
    }
    Eigen::Map<Eigen::VectorXd> r(residuals, W_.rows());
    r = W_ * d;
    if (!jacobians) return true;
    c = 0;
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const BlockRef& b = blocks_[k];
      if (jacobians[k]) {
        const Eigen::MatrixXd Wk = W_.middleCols(c, b.size);
        if (b.quaternion) {
          const Eigen::MatrixXd J_tan = Wk * Jr_inv[k];
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>> J(jacobians[k], W_.rows(), 4);
          J = J_tan * 4.0 * right_quaternion_plus_jacobian(parameters[k]).transpose();
        } else {
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[k], W_.rows(),
                                                                                               b.size);
          J = Wk;
        }
      }
      c += b.size;
    }
    return true;
  }

 private:
  std::vector<BlockRef> blocks_;
  Eigen::MatrixXd W_;
};

}  // namespace

void add_hold_prior(ceres::Problem& problem, CostStorage& storage, const HoldSpec& spec, const HoldBlocks& hb,
                    double weight) {
  if (spec.empty()) return;
  std::map<std::string, int> col;
  for (size_t i = 0; i < spec.names.size(); ++i) col[spec.names[i]] = static_cast<int>(i);
  std::vector<BlockRef> blocks;
  auto add = [&](double* ptr, bool quat, const std::string& prefix, const std::vector<std::string>& suffixes,
                 const Eigen::VectorXd& hold) {
    if (!ptr || problem.IsParameterBlockConstant(ptr)) return;
    BlockRef b;
    b.ptr = ptr;
    b.quaternion = quat;
    b.size = static_cast<int>(suffixes.size());
    b.hold = hold;
    bool any = false;
    for (const auto& s : suffixes) {
      auto it = col.find(prefix + s);
      b.columns.push_back(it == col.end() ? -1 : it->second);
      any = any || it != col.end();
    }
    if (any) blocks.push_back(b);
  };
  const std::vector<std::string> xyz = {".x", ".y", ".z"};
  Eigen::Vector4d q;
  q << spec.q_imu_cam.x(), spec.q_imu_cam.y(), spec.q_imu_cam.z(), spec.q_imu_cam.w();
  add(hb.q_imu_cam, true, "rotation", xyz, q);
  add(hb.gyro_bias, false, "gyro_bias", xyz, spec.gyro_bias_radps);
  add(hb.time_offset, false, "time_offset_s", {""}, Eigen::VectorXd::Constant(1, spec.time_offset_s));
  add(hb.p_imu_cam, false, "translation_m", xyz, spec.p_imu_cam_m);
  add(hb.accel_bias, false, "accel_bias_mps2", xyz, spec.accel_bias_mps2);
  if (blocks.empty()) return;
  // W = weight * V restricted to these blocks' columns, divided by the resolution (d_s = S^-1 d).
  int n = 0;
  for (const auto& b : blocks) n += b.size;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(spec.directions.rows(), n);
  int c = 0;
  for (const auto& b : blocks) {
    for (int i = 0; i < b.size; ++i)
      if (b.columns[i] >= 0) W.col(c + i) = weight * spec.directions.col(b.columns[i]) / spec.resolution(b.columns[i]);
    c += b.size;
  }
  // Keep only the rows that act on these blocks.
  std::vector<int> rows;
  for (int r = 0; r < W.rows(); ++r)
    if (W.row(r).norm() > 1e-9 * weight) rows.push_back(r);
  if (rows.empty()) return;
  Eigen::MatrixXd Wr(rows.size(), n);
  for (size_t r = 0; r < rows.size(); ++r) Wr.row(static_cast<Eigen::Index>(r)) = W.row(rows[r]);
  std::vector<double*> ptrs;
  for (const auto& b : blocks) ptrs.push_back(b.ptr);
  problem.AddResidualBlock(storage.make<HoldCost>(blocks, Wr), nullptr, ptrs);
}

}  // namespace camimu
