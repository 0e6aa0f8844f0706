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
  auto it = std::upper_bound(s.begin(), s.end(), t_ns, [](int64_t t, const ImuSample& x) { return t < x.t_ns; });
  return static_cast<size_t>(it - s.begin()) - 1;
}

namespace {

// Sigma <- A Sigma A^T + B Qg B^T + C Qa C^T for one step (header comment above preintegrate).
void propagate_full_covariance(Eigen::Matrix<double, 9, 9>& P, const Matrix3d& E, const Matrix3d& H, const Matrix3d& Jr,
                               const Matrix3d& Jr_half, const Matrix3d& R_m, const Vector3d& a, double dt, double sg2,
                               double sa2) {
  const Matrix3d R_m_ahat = R_m * lie::hat(a);
  // A P A^T by 3x3 blocks: A = [E^T 0 0; Av I 0; Ap dt I I] is block lower triangular with
  // Ap = dt/2 Av, and B = [B0; B1; B2] with B2 = dt/2 B1, so M = A P takes 2 products per block
  // column and (M A^T)_rc = [M_r0 E, Y_r + M_r1, dt/2 Y_r + dt M_r1 + M_r2] (Y_r = M_r0 Av^T) one
  // more per block row. The result is symmetric: its upper blocks are formed, the lower ones
  // mirrored. Since R_m is orthonormal, C Qa C^T = sa^2/dt [0 0 0; 0 dt^2 I dt^3/2 I; 0 dt^3/2 I dt^4/4 I].
  const double h = 0.5 * dt;
  const Matrix3d Et = E.transpose();
  const Matrix3d Av = -R_m_ahat * H.transpose() * dt;
  Matrix3d M[3][3];
  for (int c = 0; c < 3; ++c) {
    const Matrix3d P0 = P.block<3, 3>(0, 3 * c), P1 = P.block<3, 3>(3, 3 * c), P2 = P.block<3, 3>(6, 3 * c);
    const Matrix3d X = Av * P0;
    M[0][c] = Et * P0;
    M[1][c] = X + P1;
    M[2][c] = h * X + dt * P1 + P2;
  }
  const Matrix3d B0 = Jr * dt;
  const Matrix3d B1 = -0.5 * R_m_ahat * Jr_half * dt * dt;
  const Matrix3d B00 = B0 * B0.transpose(), B01 = B0 * B1.transpose(), B11 = B1 * B1.transpose();
  const Matrix3d* BB[3][3] = {{&B00, &B01, &B01}, {nullptr, &B11, &B11}, {nullptr, nullptr, &B11}};
  const double bb[3][3] = {{1, 1, h}, {0, 1, h}, {0, 0, h * h}};  // B_r B_c^T = bb BB
  const double qg = sg2 / dt, qa = sa2 / dt;
  const double ca[3][3] = {
      {0, 0, 0}, {0, dt * dt, 0.5 * dt * dt * dt}, {0, 0.5 * dt * dt * dt, 0.25 * dt * dt * dt * dt}};
  for (int r = 0; r < 3; ++r) {
    const Matrix3d Y = M[r][0] * Av.transpose();
    for (int c = r; c < 3; ++c) {
      const Matrix3d N = c == 0   ? Matrix3d(M[r][0] * E)
                         : c == 1 ? Matrix3d(Y + M[r][1])
                                  : Matrix3d(h * Y + dt * M[r][1] + M[r][2]);
      P.block<3, 3>(3 * r, 3 * c) = N + (qg * bb[r][c]) * *BB[r][c] + (qa * ca[r][c]) * Matrix3d::Identity();
    }
  }
  for (int r = 1; r < 3; ++r)
    for (int c = 0; c < r; ++c) P.block<3, 3>(3 * r, 3 * c) = P.block<3, 3>(3 * c, 3 * r).transpose();
}

// Linear interpolation inside the sample step [s[idx], s[idx+1]] that contains t, bias-corrected:
// w = w(t) - b_g, a = a(t) - b_a.
// With a gyro correction T_g (null: identity) the rate is T_g (w(t) - b_g), and `u` (optional)
// receives w(t) - b_g.
void measure(const std::vector<ImuSample>& s, size_t idx, int64_t t, const Vector3d& bg, const Vector3d& ba,
             Vector3d& w, Vector3d& a, const Matrix3d* Tg = nullptr, Vector3d* u_out = nullptr) {
  const ImuSample& s0 = s[idx];
  const ImuSample& s1 = s[std::min(idx + 1, s.size() - 1)];
  const double span = static_cast<double>(s1.t_ns - s0.t_ns);
  const double u = span > 0 ? static_cast<double>(t - s0.t_ns) / span : 0.0;
  w = (1.0 - u) * s0.gyro_radps + u * s1.gyro_radps - bg;
  a = (1.0 - u) * s0.accel_mps2 + u * s1.accel_mps2 - ba;
  if (u_out) *u_out = w;
  if (Tg) w = *Tg * w;
}

// W = [u_x I, u_y I, u_z I]: D u = W vec(D) for a 3 x 3 D stored column-major.
Eigen::Matrix<double, 3, 9> rate_matrix_jacobian(const Vector3d& u) {
  Eigen::Matrix<double, 3, 9> W = Eigen::Matrix<double, 3, 9>::Zero();
  for (int c = 0; c < 3; ++c) W.block<3, 3>(0, 3 * c).diagonal().setConstant(u(c));
  return W;
}

// What every step of one preintegrate call reads.
struct StepInputs {
  const std::vector<ImuSample>& s;
  const Vector3d& bg;
  const Vector3d& ba;
  double sg2, sa2;  // gyro and accel noise densities squared
  CovarianceMode covariance;
  bool rotation_only;
  double covariance_step_s;
  const Matrix3d* Tg;       // null: identity
  IntrinsicsJacobians* ij;  // null: not computed
};

// The coarse covariance step being merged: dR at its start, its length so far, and the integral
// of the acceleration (start frame).
struct CoarseCovarianceStep {
  Matrix3d R0 = Matrix3d::Identity();
  double dt = 0;
  Vector3d a_sum = Vector3d::Zero();
};

// One step's midpoint quantities (header comment): E = Exp(w dt), J_r(w dt); for the translation
// terms also H = Exp(w dt / 2), J_r(w dt / 2), R_m = dR H, R_m a, R_m [a]x and
// G = H^T dR_dbg - 1/2 J_r(w dt/2) dt.
struct MidpointStep {
  double dt = 0;
  Vector3d a;
  Matrix3d E, Jr, H, Jr_half, R_m, R_m_ahat, G;
  Vector3d R_m_a;
};

// Covariance on steps of up to covariance_step_s (merged samples; header): the step joins the
// coarse one, which is propagated over its mean rate and acceleration when it is flushed.
// Flush when one more sample period would exceed the step (so slow IMUs, 200 Hz and below
// with the default, and partial steps at the window ends keep per-sample steps), and at
// the window end.
void merge_full_covariance_step(const StepInputs& in, CoarseCovarianceStep& c, Eigen::Matrix<double, 9, 9>& P,
                                const Matrix3d& dR, const MidpointStep& m, double period_s, bool window_end) {
  if (c.dt == 0) c.R0 = dR;
  c.dt += m.dt;
  c.a_sum += (c.R0.transpose() * m.R_m_a) * m.dt;  // acceleration in the coarse step's start frame
  if (c.dt + period_s > in.covariance_step_s || window_end) {
    if (c.dt == m.dt) {
      propagate_full_covariance(P, m.E, m.H, m.Jr, m.Jr_half, m.R_m, m.a, m.dt, in.sg2, in.sa2);
    } else {
      const Matrix3d E_c = c.R0.transpose() * dR * m.E;
      const Vector3d phi = lie::log(E_c);
      const Matrix3d H_c = lie::exp(0.5 * phi);
      const Vector3d a_mid = H_c.transpose() * (c.a_sum / c.dt);
      propagate_full_covariance(P, E_c, H_c, lie::right_jacobian(phi), lie::right_jacobian(0.5 * phi), c.R0 * H_c,
                                a_mid, c.dt, in.sg2, in.sa2);
    }
    c.dt = 0;
    c.a_sum.setZero();
  }
}

// dp, dv and their bias Jacobians over one step (header comment).
void integrate_translation(Preintegrated& out, const MidpointStep& m) {
  const double dt = m.dt;
  const Matrix3d R_m_diag_a = m.R_m * m.a.asDiagonal();
  out.d_dp_d_sa += out.d_dv_d_sa * dt + 0.5 * R_m_diag_a * dt * dt;
  out.d_dv_d_sa += R_m_diag_a * dt;
  out.d_dp_d_ba += out.d_dv_d_ba * dt - 0.5 * m.R_m * dt * dt;
  const Matrix3d AG = m.R_m_ahat * m.G;
  out.d_dp_d_bg += out.d_dv_d_bg * dt - (0.5 * dt * dt) * AG;
  out.d_dv_d_ba -= m.R_m * dt;
  out.d_dv_d_bg -= AG * dt;
  out.dp += out.dv * dt + 0.5 * m.R_m_a * dt * dt;
  out.dv += m.R_m_a * dt;
}

// The intrinsics' translation Jacobians over one step (header comment), before dR_dTg moves on.
void integrate_intrinsics_translation(IntrinsicsJacobians& ij, const MidpointStep& m,
                                      const Eigen::Matrix<double, 3, 9>& W) {
  const double dt = m.dt;
  const Eigen::Matrix<double, 3, 9> G_T = m.H.transpose() * ij.d_dR_d_tg + (0.5 * dt) * m.Jr_half * W;
  ij.d_dp_d_tg += ij.d_dv_d_tg * dt - (0.5 * dt * dt) * m.R_m_ahat * G_T;
  ij.d_dv_d_tg -= (m.R_m_ahat * G_T) * dt;
  Matrix3d S = Matrix3d::Zero();  // columns d(T_a a)/dT_yx, /dT_zx, /dT_zy
  S(1, 0) = m.a.x();
  S(2, 1) = m.a.x();
  S(2, 2) = m.a.y();
  const Matrix3d R_m_S = m.R_m * S;
  ij.d_dp_d_ma += ij.d_dv_d_ma * dt + 0.5 * R_m_S * dt * dt;
  ij.d_dv_d_ma += R_m_S * dt;
}

// One step [t, t_next] inside the sample step k: the midpoint measurement, then the updates of
// the header comment (translation terms and covariance, then the rotation and its Jacobian).
void integrate_step(const StepInputs& in, CoarseCovarianceStep& coarse, size_t k, int64_t t, int64_t t_next,
                    int64_t t_j_ns, Preintegrated& out) {
  const std::vector<ImuSample>& s = in.s;
  Matrix3d& dR = out.dR;
  Eigen::Matrix<double, 9, 9>& P = out.covariance;
  MidpointStep m;
  m.dt = 1e-9 * static_cast<double>(t_next - t);
  const double dt = m.dt;
  Vector3d w, u;
  measure(s, k, t + (t_next - t) / 2, in.bg, in.ba, w, m.a, in.Tg, &u);

  const Vector3d wdt = w * dt;
  // Exp and J_r as polynomials in one hat matrix each step (lie::so3_coefficients; c at |w dt|,
  // h at |w dt / 2|). rotation_only (step 1) needs dR, d_dR_d_bg and the rotation covariance:
  //   K = (w dt)^:       E = I + c.a K + c.b K^2,   J_r(w dt) = I - c.b K + c.c K^2.
  // Otherwise the translation terms also need the half step, and (w dt)^ = 2 K:
  //   K = (w dt / 2)^:   H = I + h.a K + h.b K^2,   J_r(w dt / 2) = I - h.b K + h.c K^2,
  //                      J_r(w dt) = I - 2 c.b K + 4 c.c K^2,   E = H^2.
  if (in.rotation_only) {
    const Matrix3d K = lie::hat(wdt), KK = K * K;
    const lie::So3Coefficients<double> c = lie::so3_coefficients(wdt.squaredNorm());
    m.E = Matrix3d::Identity() + c.a * K + c.b * KK;
    m.Jr = Matrix3d::Identity() - c.b * K + c.c * KK;
  } else {
    const Vector3d half = 0.5 * wdt;
    const Matrix3d K = lie::hat(half), KK = K * K;
    const lie::So3Coefficients<double> h = lie::so3_coefficients(half.squaredNorm());
    const lie::So3Coefficients<double> c = lie::so3_coefficients(wdt.squaredNorm());
    m.H = Matrix3d::Identity() + h.a * K + h.b * KK;
    m.Jr_half = Matrix3d::Identity() - h.b * K + h.c * KK;
    m.Jr = Matrix3d::Identity() - (2.0 * c.b) * K + (4.0 * c.c) * KK;
    m.E = m.H * m.H;
    m.R_m = dR * m.H;
    m.R_m_a = m.R_m * m.a;
    m.R_m_ahat = m.R_m * lie::hat(m.a);
    m.G = m.H.transpose() * out.d_dR_d_bg - 0.5 * dt * m.Jr_half;

    if (in.covariance == CovarianceMode::full) {
      const double period_s = k + 1 < s.size() ? 1e-9 * static_cast<double>(s[k + 1].t_ns - s[k].t_ns) : dt;
      merge_full_covariance_step(in, coarse, P, dR, m, period_s, t_next >= t_j_ns);
    }
    if (in.ij) integrate_intrinsics_translation(*in.ij, m, rate_matrix_jacobian(u));
    integrate_translation(out, m);
  }
  const Matrix3d& E = m.E;
  const Matrix3d& Jr = m.Jr;
  if (in.covariance == CovarianceMode::rotation) {
    // P00 <- E^T P00 E + sg^2/dt (J_r dt)(J_r dt)^T
    const Matrix3d P00 = P.block<3, 3>(0, 0);
    P.block<3, 3>(0, 0) = E.transpose() * P00 * E + (in.sg2 * dt) * Jr * Jr.transpose();
  }
  if (in.ij) in.ij->d_dR_d_tg = E.transpose() * in.ij->d_dR_d_tg + (Jr * dt) * rate_matrix_jacobian(u);
  out.d_dR_d_bg = E.transpose() * out.d_dR_d_bg - Jr * dt;
  dR = dR * E;
}

}  // namespace

Preintegrated preintegrate(const std::vector<ImuSample>& s, int64_t t_i_ns, int64_t t_j_ns, const Vector3d& bg,
                           const Vector3d& ba, const ImuNoise& noise, int64_t max_step_ns, size_t* hint,
                           CovarianceMode covariance, bool rotation_only, double covariance_step_s,
                           const Matrix3d& gyro_correction, bool intrinsics_jacobians) {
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
  // The identity correction takes the path without it (bit-identical to no intrinsics).
  const Matrix3d* Tg = gyro_correction.isIdentity(0.0) ? nullptr : &gyro_correction;
  std::shared_ptr<IntrinsicsJacobians> ij;
  if (intrinsics_jacobians) {
    ij = std::make_shared<IntrinsicsJacobians>();
    ij->gyro_correction_lin = gyro_correction;
  }
  const StepInputs in{s, bg, ba, sg2, sa2, covariance, rotation_only, covariance_step_s, Tg, ij.get()};
  {
    Vector3d a;
    measure(s, k, t_i_ns, bg, ba, out.omega_i_radps, a, Tg);
  }

  CoarseCovarianceStep coarse;
  int64_t t = t_i_ns;
  while (t < t_j_ns) {
    if (k + 1 < s.size() && s[k + 1].t_ns - s[k].t_ns > max_step_ns) return out;  // gap
    const int64_t t_next = std::min(t_j_ns, k + 1 < s.size() ? s[k + 1].t_ns : t_j_ns);
    if (t_next <= t) {  // t sits exactly on s[k+1]
      ++k;
      continue;
    }
    integrate_step(in, coarse, k, t, t_next, t_j_ns, out);
    t = t_next;
    if (k + 1 < s.size() && t >= s[k + 1].t_ns) ++k;
  }
  // Re-orthonormalise the accumulated rotation.
  out.dR = Eigen::Quaterniond(out.dR).normalized().toRotationMatrix();
  {
    Vector3d a;
    const size_t kj = find_sample(s, t_j_ns, k > 0 ? k - 1 : 0);
    measure(s, kj, t_j_ns, bg, ba, out.omega_j_radps, a, Tg);
  }
  if (Tg) {  // the recursions' sums are per unit rate change; a bias change d moves the rate by -T_g d
    out.d_dR_d_bg = out.d_dR_d_bg * *Tg;
    out.d_dv_d_bg = out.d_dv_d_bg * *Tg;
    out.d_dp_d_bg = out.d_dp_d_bg * *Tg;
  }
  out.intrinsics = std::move(ij);
  out.valid = true;
  return out;
}

Preintegrated compose(const Preintegrated& a, const Preintegrated& b) {
  using lie::hat;
  Preintegrated c;
  c.valid = a.valid && b.valid;
  c.t_i_ns = a.t_i_ns;
  c.t_j_ns = b.t_j_ns;
  c.dt_s = a.dt_s + b.dt_s;
  c.gyro_bias_lin_radps = a.gyro_bias_lin_radps;
  c.accel_bias_lin_mps2 = a.accel_bias_lin_mps2;
  c.omega_i_radps = a.omega_i_radps;
  c.omega_j_radps = b.omega_j_radps;
  const Matrix3d& Ra = a.dR;
  const Matrix3d dv_b_x = hat(b.dv), dp_b_x = hat(b.dp);
  c.dR = Ra * b.dR;
  c.dv = a.dv + Ra * b.dv;
  c.dp = a.dp + a.dv * b.dt_s + Ra * b.dp;
  c.d_dR_d_bg = b.dR.transpose() * a.d_dR_d_bg + b.d_dR_d_bg;
  c.d_dv_d_bg = a.d_dv_d_bg - Ra * dv_b_x * a.d_dR_d_bg + Ra * b.d_dv_d_bg;
  c.d_dv_d_ba = a.d_dv_d_ba + Ra * b.d_dv_d_ba;
  c.d_dp_d_bg = a.d_dp_d_bg + a.d_dv_d_bg * b.dt_s - Ra * dp_b_x * a.d_dR_d_bg + Ra * b.d_dp_d_bg;
  c.d_dp_d_ba = a.d_dp_d_ba + a.d_dv_d_ba * b.dt_s + Ra * b.d_dp_d_ba;
  c.d_dv_d_sa = a.d_dv_d_sa + Ra * b.d_dv_d_sa;
  c.d_dp_d_sa = a.d_dp_d_sa + a.d_dv_d_sa * b.dt_s + Ra * b.d_dp_d_sa;
  if (a.intrinsics && b.intrinsics) {
    const IntrinsicsJacobians &ia = *a.intrinsics, &ib = *b.intrinsics;
    auto ic = std::make_shared<IntrinsicsJacobians>();
    ic->gyro_correction_lin = ia.gyro_correction_lin;
    ic->d_dR_d_tg = b.dR.transpose() * ia.d_dR_d_tg + ib.d_dR_d_tg;
    ic->d_dv_d_tg = ia.d_dv_d_tg - Ra * dv_b_x * ia.d_dR_d_tg + Ra * ib.d_dv_d_tg;
    ic->d_dp_d_tg = ia.d_dp_d_tg + ia.d_dv_d_tg * b.dt_s - Ra * dp_b_x * ia.d_dR_d_tg + Ra * ib.d_dp_d_tg;
    ic->d_dv_d_ma = ia.d_dv_d_ma + Ra * ib.d_dv_d_ma;
    ic->d_dp_d_ma = ia.d_dp_d_ma + ia.d_dv_d_ma * b.dt_s + Ra * ib.d_dp_d_ma;
    c.intrinsics = std::move(ic);
  }
  // F and G are sparse; by 3x3 blocks (a 9x9 product each would be ~10x the work: rows over many
  // poses compose hundreds of thousands of pieces on a 1 h recording).
  const Matrix3d M1 = -Ra * dv_b_x, M2 = -Ra * dp_b_x, RbT = b.dR.transpose();
  const double t = b.dt_s;
  auto A = [&](int i, int j) { return a.covariance.block<3, 3>(3 * i, 3 * j); };
  Matrix3d FA[3][3];  // F Sigma_a
  for (int j = 0; j < 3; ++j) {
    FA[0][j] = RbT * A(0, j);
    FA[1][j] = M1 * A(0, j) + A(1, j);
    FA[2][j] = M2 * A(0, j) + t * A(1, j) + A(2, j);
  }
  auto B = [&](int i, int j) { return b.covariance.block<3, 3>(3 * i, 3 * j); };
  for (int i = 0; i < 3; ++i) {
    const Matrix3d Gi = i == 0 ? Matrix3d::Identity() : Ra;  // G = diag(I, R_a, R_a)
    c.covariance.block<3, 3>(3 * i, 0) = FA[i][0] * RbT.transpose() + Gi * B(i, 0);
    c.covariance.block<3, 3>(3 * i, 3) = FA[i][0] * M1.transpose() + FA[i][1] + Gi * B(i, 1) * Ra.transpose();
    c.covariance.block<3, 3>(3 * i, 6) =
        FA[i][0] * M2.transpose() + t * FA[i][1] + FA[i][2] + Gi * B(i, 2) * Ra.transpose();
  }
  return c;
}

}  // namespace camimu
