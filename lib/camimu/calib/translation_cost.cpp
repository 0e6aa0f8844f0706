#include "camimu/calib/translation_cost.hpp"

#include "camimu/calib/right_quaternion_manifold.hpp"

namespace camimu {

using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

bool TranslationCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  TranslationState x;
  x.q_imu_cam = Eigen::Quaterniond(parameters[0][3], parameters[0][0], parameters[0][1], parameters[0][2]);
  x.gyro_bias_radps = Vector3d(parameters[1]);
  x.v_i = Vector3d(parameters[2]);
  x.v_j = Vector3d(parameters[3]);
  x.gravity_unit = Vector3d(parameters[4]);
  x.log_scale = parameters[5][0];
  x.p_imu_cam_m = Vector3d(parameters[6]);
  x.accel_bias_mps2 = Vector3d(parameters[7]);
  x.accel_scale = Vector3d(parameters[8]);
  const TranslationLinearisation t =
      linearise_translation(m_, x, jacobians ? TranslationJacobians::all : TranslationJacobians::none);
  Vec6::Map(residuals) = t.residual;
  if (!jacobians) return true;
  using RowMat63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
  if (jacobians[0])
    Eigen::Matrix<double, 6, 4, Eigen::RowMajor>::Map(jacobians[0]) =
        lift_quaternion_jacobian<6>(t.d_r_d_phi, parameters[0]);
  if (jacobians[1]) RowMat63::Map(jacobians[1]) = t.d_r_d_bg;
  if (jacobians[2]) RowMat63::Map(jacobians[2]) = t.d_r_d_vi;
  if (jacobians[3]) RowMat63::Map(jacobians[3]) = t.d_r_d_vj;
  if (jacobians[4]) RowMat63::Map(jacobians[4]) = t.d_r_d_u;
  if (jacobians[5]) Vec6::Map(jacobians[5]) = t.d_r_d_sigma;
  if (jacobians[6]) RowMat63::Map(jacobians[6]) = t.d_r_d_p;
  if (jacobians[7]) RowMat63::Map(jacobians[7]) = t.d_r_d_ba;
  if (jacobians[8]) RowMat63::Map(jacobians[8]) = t.d_r_d_ta;
  return true;
}

}  // namespace camimu
