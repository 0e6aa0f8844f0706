#include "camimu/imu/preintegration.hpp"

#include <algorithm>

#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Vector3d;

size_t find_sample(const std::vector<ImuSample>& s, int64_t t_ns, size_t hint) {
  if (s.empty() || t_ns <= s.front().t_ns) return 0;
  if (hint < s.size() && s[hint].t_ns <= t_ns) {
    // Walk forwards a few steps; fall back to bisection when far.
    for (int k = 0; k < 16; ++k) {
      if (hint + 1 >= s.size() || s[hint + 1].t_ns > t_ns) return hint;
      ++hint;
    }
  }
  auto it = std::upper_bound(s.begin(), s.end(), t_ns,
                             [](int64_t t, const ImuSample& x) { return t < x.t_ns; });
  return static_cast<size_t>(it - s.begin()) - 1;
}

ImuSample interpolate_imu(const std::vector<ImuSample>& s, int64_t t_ns, size_t* hint) {
  const size_t k = find_sample(s, t_ns, hint ? *hint : 0);
  if (hint) *hint = k;
  ImuSample out;
  out.t_ns = t_ns;
  if (k + 1 >= s.size() || t_ns <= s[k].t_ns) {
    out.gyro_radps = s[k].gyro_radps;
    out.accel_mps2 = s[k].accel_mps2;
    return out;
  }
  const double u = static_cast<double>(t_ns - s[k].t_ns) / static_cast<double>(s[k + 1].t_ns - s[k].t_ns);
  out.gyro_radps = (1.0 - u) * s[k].gyro_radps + u * s[k + 1].gyro_radps;
  out.accel_mps2 = (1.0 - u) * s[k].accel_mps2 + u * s[k + 1].accel_mps2;
  return out;
}

namespace {

// Sigma <- A Sigma A^T + B Qg B^T + C Qa C^T for one step (header comment above preintegrate).
void propagate_full_covariance(Eigen::Matrix<double, 9, 9>& P, const Matrix3d& E, const Matrix3d& H, const Matrix3d& Jr,
                               const Matrix3d& Jr_half, const Matrix3d& R_m, const Vector3d& a, double dt, double sg2,
                               double sa2) {
  const Matrix3d R_m_ahat = R_m * lie::hat(a);
  // A P A^T by 3x3 blocks (A is block lower triangular), then the noise terms. Since R_m is
  // orthonormal, C Qa C^T = sa^2/dt [0 0 0; 0 dt^2 I dt^3/2 I; 0 dt^3/2 I dt^4/4 I].
  const Matrix3d Et = E.transpose();
  const Matrix3d Av = -R_m_ahat * H.transpose() * dt;
  const Matrix3d Ap = 0.5 * dt * Av;
  Matrix3d M[3][3];
  for (int c = 0; c < 3; ++c) {
    const Matrix3d P0 = P.block<3, 3>(0, 3 * c), P1 = P.block<3, 3>(3, 3 * c), P2 = P.block<3, 3>(6, 3 * c);
    M[0][c] = Et * P0;
    M[1][c] = Av * P0 + P1;
    M[2][c] = Ap * P0 + dt * P1 + P2;
  }
  const Matrix3d B0 = Jr * dt;
  const Matrix3d B1 = -0.5 * R_m_ahat * Jr_half * dt * dt;
  const Matrix3d B2 = 0.5 * dt * B1;
  const Matrix3d Bs[3] = {B0, B1, B2};
  const double qg = sg2 / dt, qa = sa2 / dt;
  const double ca[3][3] = {{0, 0, 0}, {0, dt * dt, 0.5 * dt * dt * dt}, {0, 0.5 * dt * dt * dt, 0.25 * dt * dt * dt * dt}};
  for (int r = 0; r < 3; ++r) {
    const Matrix3d N0 = M[r][0] * E;
    const Matrix3d N1 = M[r][0] * Av.transpose() + M[r][1];
    const Matrix3d N2 = M[r][0] * Ap.transpose() + dt * M[r][1] + M[r][2];
    const Matrix3d Ns[3] = {N0, N1, N2};
    for (int c = 0; c < 3; ++c)
      P.block<3, 3>(3 * r, 3 * c) = Ns[c] + qg * Bs[r] * Bs[c].transpose() + (qa * ca[r][c]) * Matrix3d::Identity();
  }
}

}  // namespace

Preintegrated preintegrate(const std::vector<ImuSample>& s, int64_t t_i_ns, int64_t t_j_ns,
                           const Vector3d& bg, const Vector3d& ba, const ImuNoise& noise,
                           int64_t max_step_ns, size_t* hint, CovarianceMode covariance, bool rotation_only,
                           double covariance_step_s) {
  Preintegrated out;
  out.t_i_ns = t_i_ns;
  out.t_j_ns = t_j_ns;
  out.dt_s = 1e-9 * static_cast<double>(t_j_ns - t_i_ns);
  out.gyro_bias_lin_radps = bg;
  out.accel_bias_lin_mps2 = ba;
  if (s.size() < 2 || t_j_ns <= t_i_ns || t_i_ns < s.front().t_ns || t_j_ns > s.back().t_ns) return out;

  size_t k = find_sample(s, t_i_ns, hint ? *hint : 0);
  if (hint) *hint = k;
  const double sg2 = noise.gyro_noise_density_radps_sqrthz * noise.gyro_noise_density_radps_sqrthz;
  const double sa2 = noise.accel_noise_density_mps2_sqrthz * noise.accel_noise_density_mps2_sqrthz;

  // Linear interpolation inside the sample step [s[k], s[k+1]] that contains t.
  auto measure = [&](size_t idx, int64_t t, Vector3d& w, Vector3d& a) {
    const ImuSample& s0 = s[idx];
    const ImuSample& s1 = s[std::min(idx + 1, s.size() - 1)];
    const double span = static_cast<double>(s1.t_ns - s0.t_ns);
    const double u = span > 0 ? static_cast<double>(t - s0.t_ns) / span : 0.0;
    w = (1.0 - u) * s0.gyro_radps + u * s1.gyro_radps - bg;
    a = (1.0 - u) * s0.accel_mps2 + u * s1.accel_mps2 - ba;
  };
  {
    Vector3d a;
    measure(k, t_i_ns, out.omega_i_radps, a);
  }

  Matrix3d& dR = out.dR;
  Eigen::Matrix<double, 9, 9>& P = out.covariance;
  Matrix3d cov_R0 = Matrix3d::Identity();  // coarse covariance step: dR at its start,
  double cov_dt = 0;                        // its length so far,
  Vector3d cov_a_sum = Vector3d::Zero();    // and the integral of the acceleration (start frame)
  int64_t t = t_i_ns;
  while (t < t_j_ns) {
    if (k + 1 < s.size() && s[k + 1].t_ns - s[k].t_ns > max_step_ns) return out;  // gap
    const int64_t t_next = std::min(t_j_ns, k + 1 < s.size() ? s[k + 1].t_ns : t_j_ns);
    if (t_next <= t) {  // t sits exactly on s[k+1]
      ++k;
      continue;
    }
    const double dt = 1e-9 * static_cast<double>(t_next - t);
    Vector3d w, a;
    measure(k, t + (t_next - t) / 2, w, a);

    const Vector3d wdt = w * dt;
    const Matrix3d Jr = lie::right_jacobian(wdt);
    // rotation_only (step 1): dR, d_dR_d_bg and the rotation covariance, one Exp and one J_r per
    // step. Otherwise E = Exp(w dt) = Exp(w dt / 2)^2 from the half-step rotation the translation
    // terms need anyway.
    Matrix3d E;
    if (rotation_only) {
      E = lie::exp(wdt);
    } else {
      const Matrix3d H = lie::exp(0.5 * wdt);
      E = H * H;
      const Matrix3d Jr_half = lie::right_jacobian(0.5 * wdt);
      const Matrix3d R_m = dR * H;
      const Vector3d R_m_a = R_m * a;
      const Matrix3d R_m_ahat = R_m * lie::hat(a);
      const Matrix3d G = H.transpose() * out.d_dR_d_bg - 0.5 * dt * Jr_half;

      if (covariance == CovarianceMode::full) {
        // Covariance on steps of up to covariance_step_s (merged samples; header).
        if (cov_dt == 0) cov_R0 = dR;
        cov_dt += dt;
        cov_a_sum += (cov_R0.transpose() * R_m_a) * dt;  // acceleration in the coarse step's start frame
        // Flush when one more sample period would exceed the step (so slow IMUs, 200 Hz and below
        // with the default, and partial steps at the window ends keep per-sample steps), and at
        // the window end.
        const double period_s = k + 1 < s.size() ? 1e-9 * static_cast<double>(s[k + 1].t_ns - s[k].t_ns) : dt;
        if (cov_dt + period_s > covariance_step_s || t_next >= t_j_ns) {
          if (cov_dt == dt) {
            propagate_full_covariance(P, E, H, Jr, Jr_half, R_m, a, dt, sg2, sa2);
          } else {
            const Matrix3d E_c = cov_R0.transpose() * dR * E;
            const Vector3d phi = lie::log(E_c);
            const Matrix3d H_c = lie::exp(0.5 * phi);
            const Vector3d a_mid = H_c.transpose() * (cov_a_sum / cov_dt);
            propagate_full_covariance(P, E_c, H_c, lie::right_jacobian(phi), lie::right_jacobian(0.5 * phi),
                                      cov_R0 * H_c, a_mid, cov_dt, sg2, sa2);
          }
          cov_dt = 0;
          cov_a_sum.setZero();
        }
      }

      out.d_dp_d_ba += out.d_dv_d_ba * dt - 0.5 * R_m * dt * dt;
      out.d_dp_d_bg += out.d_dv_d_bg * dt - 0.5 * R_m_ahat * G * dt * dt;
      out.d_dv_d_ba -= R_m * dt;
      out.d_dv_d_bg -= R_m_ahat * G * dt;
      out.dp += out.dv * dt + 0.5 * R_m_a * dt * dt;
      out.dv += R_m_a * dt;
    }
    if (covariance == CovarianceMode::rotation) {
      // P00 <- E^T P00 E + sg^2/dt (J_r dt)(J_r dt)^T
      const Matrix3d P00 = P.block<3, 3>(0, 0);
      P.block<3, 3>(0, 0) = E.transpose() * P00 * E + (sg2 * dt) * Jr * Jr.transpose();
    }
    out.d_dR_d_bg = E.transpose() * out.d_dR_d_bg - Jr * dt;
    dR = dR * E;

    t = t_next;
    if (k + 1 < s.size() && t >= s[k + 1].t_ns) ++k;
  }
  // Re-orthonormalise the accumulated rotation.
  dR = Eigen::Quaterniond(dR).normalized().toRotationMatrix();
  {
    Vector3d a;
    const size_t kj = find_sample(s, t_j_ns, k > 0 ? k - 1 : 0);
    measure(kj, t_j_ns, out.omega_j_radps, a);
  }
  out.valid = true;
  return out;
}

}  // namespace camimu
