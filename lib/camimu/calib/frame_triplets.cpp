#include "camimu/calib/frame_triplets.hpp"

namespace camimu {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Window {
  size_t first = 0, last = 0;  // interval indices
  double dt = 0;
  Matrix3d dR = Matrix3d::Identity();
  Vector3d dv = Vector3d::Zero(), dp = Vector3d::Zero();
  size_t count = 0;
};

}  // namespace

CameraImuRotations camera_imu_rotations(const std::vector<TranslationInterval>& iv,
                                        const Eigen::Quaterniond& q_imu_cam) {
  const Matrix3d R_imu_cam = q_imu_cam.toRotationMatrix();
  CameraImuRotations r;
  r.R_i.reserve(iv.size());
  r.R_j.reserve(iv.size());
  r.R_ij.reserve(iv.size());
  for (const TranslationInterval& m : iv) {
    r.R_i.push_back(m.R_world_cam_i * R_imu_cam.transpose());
    r.R_j.push_back(m.R_world_cam_j * R_imu_cam.transpose());
    r.R_ij.push_back(r.R_i.back().transpose() * r.R_j.back());
  }
  return r;
}

std::vector<FrameTriplet> frame_triplets(const std::vector<TranslationInterval>& iv, const std::vector<size_t>& pose_i,
                                         const std::vector<size_t>& pose_j, const Eigen::Quaterniond& q_imu_cam,
                                         double window_s, size_t per_window) {
  return frame_triplets(iv, pose_i, pose_j, camera_imu_rotations(iv, q_imu_cam), window_s, per_window);
}

std::vector<FrameTriplet> frame_triplets(const std::vector<TranslationInterval>& iv, const std::vector<size_t>& pose_i,
                                         const std::vector<size_t>& pose_j, const CameraImuRotations& rot,
                                         double window_s, size_t per_window) {
  std::vector<Window> windows;
  if (per_window > 0) windows.reserve(iv.size() / per_window + 1);
  Window w;
  bool open = false;
  for (size_t k = 0; k < iv.size(); ++k) {
    if (open && pose_i[k] != pose_j[k - 1]) open = false;  // chain broken by a dropped interval
    if (!open) {
      w = Window{};
      w.first = k;
      open = true;
    }
    w.dp += w.dv * iv[k].dt_s + w.dR * iv[k].dp;
    w.dv += w.dR * iv[k].dv;
    w.dR = w.dR * rot.R_ij[k];
    w.dt += iv[k].dt_s;
    w.last = k;
    ++w.count;
    if (per_window > 0 ? w.count >= per_window : w.dt >= window_s) {
      windows.push_back(w);
      open = false;
    }
  }
  std::vector<FrameTriplet> out;
  out.reserve(windows.size());
  for (size_t k = 0; k + 1 < windows.size(); ++k) {
    const Window& A = windows[k];
    const Window& B = windows[k + 1];
    if (pose_j[A.last] != pose_i[B.first]) continue;
    const TranslationInterval& a0 = iv[A.first];
    const TranslationInterval& b0 = iv[B.first];
    const TranslationInterval& b1 = iv[B.last];
    const Matrix3d& R1 = rot.R_i[A.first];
    const Matrix3d& R2 = rot.R_i[B.first];
    const Matrix3d& R3 = rot.R_j[B.last];
    const Vector3d P1 = a0.p_world_cam_i, P2 = b0.p_world_cam_i, P3 = b1.p_world_cam_j;
    FrameTriplet t;
    t.t12 = A.dt;
    t.t23 = B.dt;
    t.lambda = (P3 - P2) * t.t12 - (P2 - P1) * t.t23;
    t.Phi = -((R3 - R2) * t.t12 - (R2 - R1) * t.t23);
    t.beta = -0.5 * t.t12 * t.t23 * (t.t12 + t.t23) * Matrix3d::Identity();
    t.gamma = R2 * B.dp * t.t12 - R1 * A.dp * t.t23 + R1 * A.dv * t.t12 * t.t23;
    out.push_back(t);
  }
  return out;
}

}  // namespace camimu
