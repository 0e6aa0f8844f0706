// SO(3) helpers: hat, Exp, Log and the right/left Jacobians with their inverses.
// Math: docs/math.md §0. With theta = |phi|:
//   J_r(phi)    = I - (1-cos t)/t^2 phi^ + (t - sin t)/t^3 phi^^
//   J_r^-1(phi) = I + 1/2 phi^ + (1/t^2 - (1+cos t)/(2 t sin t)) phi^^
//   J_l(phi) = J_r(-phi),  J_l^-1(phi) = J_r^-1(-phi)
// Identities: Log(Exp(phi) Exp(d)) ~ phi + J_r^-1(phi) d;  Exp(phi + d) ~ Exp(phi) Exp(J_r(phi) d).
// Small angles (theta < 0.01 rad: every 1 kHz IMU step) use the series through theta^6, which
// are exact to double precision there (next terms < 1e-21 relative) and avoid the cancellation
// of 1 - cos t and t - sin t; they also skip sqrt, sin and cos.
//
// Every function is templated on the scalar T (as in Sophus), so that ceres::Jet runs the same
// formulas and series branches: the AutoDiff twins of the analytic costs
// (tests/calib/autodiff_twins.hpp) differentiate them. The scalar functions are found by
// argument-dependent lookup (ceres::sin etc. for a Jet), and the series branches take no sqrt, so
// a Jet's derivative stays finite at exactly zero angle. The library calls the double overloads
// at the end, which are the templates at T = double (one implementation; the outputs of every
// shared case were the same bits as with the earlier separate double copies).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace camimu::lie {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr double kSeriesThetaSq = 1e-4;  // theta < 0.01 rad

template <typename T>
using Mat3T = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Vec3T = Eigen::Matrix<T, 3, 1>;

// ---- Any scalar T (double, ceres::Jet) ----------------------------------------------------------

template <typename T>
inline Mat3T<T> hat(const Vec3T<T>& v) {
  Mat3T<T> m;
  m << T(0), -v.z(), v.y(), v.z(), T(0), -v.x(), -v.y(), v.x(), T(0);
  return m;
}

template <typename T>
inline Vec3T<T> vee(const Mat3T<T>& m) {
  return Vec3T<T>(m(2, 1), m(0, 2), m(1, 0));
}

// Unit quaternion of Exp(phi).
template <typename T>
inline Eigen::Quaternion<T> exp_q(const Vec3T<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  const T theta = sqrt(theta_sq);
  T w, k;  // q = [w, k*phi]
  if (theta_sq < kSeriesThetaSq) {
    const T t2 = theta_sq;  // cos(t/2), sin(t/2)/t
    w = 1.0 - t2 / 8.0 * (1.0 - t2 / 48.0 * (1.0 - t2 / 120.0));
    k = 0.5 * (1.0 - t2 / 24.0 * (1.0 - t2 / 80.0 * (1.0 - t2 / 168.0)));
  } else {
    w = cos(0.5 * theta);
    k = sin(0.5 * theta) / theta;
  }
  return Eigen::Quaternion<T>(w, k * phi.x(), k * phi.y(), k * phi.z());
}

// The coefficients of Exp and J_r as polynomials in phi^ (t = theta = |phi|):
//   a = sin t / t,   b = (1 - cos t) / t^2,   c = (t - sin t) / t^3,
//   Exp(phi) = I + a phi^ + b phi^^,   J_r(phi) = I - b phi^ + c phi^^,
// by their series below kSeriesThetaSq (header comment). A caller that needs both at related
// angles (imu/preintegration.cpp: Exp and J_r at phi / 2, J_r at phi) forms phi^ and phi^^ once.
template <typename T>
struct So3Coefficients {
  T a, b, c;
};

template <typename T>
inline So3Coefficients<T> so3_coefficients(const T& theta_sq) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (theta_sq < kSeriesThetaSq) {
    const T t2 = theta_sq;
    return {1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0)),
            0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0))),
            (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0))) / 6.0};
  }
  const T theta = sqrt(theta_sq);
  return {sin(theta) / theta, (1.0 - cos(theta)) / theta_sq, (theta - sin(theta)) / (theta_sq * theta)};
}

template <typename T>
inline Mat3T<T> exp(const Vec3T<T>& phi) {
  const So3Coefficients<T> k = so3_coefficients<T>(phi.squaredNorm());
  const Mat3T<T> K = hat<T>(phi);
  return Mat3T<T>::Identity() + k.a * K + k.b * K * K;
}

// Log of a unit quaternion, angle in [0, pi]; robust near 0 and near pi. The series branch
// (s = |vec| < 1e-8) takes s^2 as vec's squared norm, not s * s: a Jet's s = sqrt(s^2) has no
// derivative at s = 0. In double the two differ in the last bit of s^2 only, and there the whole
// s^2 term is below half an ulp of 2/w (|q| = 1: s^2 < 1e-16, w ~ 1), so the result is the same.
template <typename T>
inline Vec3T<T> log_q(const Eigen::Quaternion<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  Eigen::Quaternion<T> q = q_in;
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();  // shortest rotation
  const Vec3T<T> v = q.vec();
  const T s_sq = v.squaredNorm();
  const T s = sqrt(s_sq);  // = v.norm()
  if (s < 1e-8) {
    // 2 atan(s/w)/s ~ 2/w (1 - s^2/(3 w^2))
    const T w = q.w();
    return (2.0 / w - 2.0 * s_sq / (3.0 * w * w * w)) * v;
  }
  const T theta = 2.0 * atan2(s, q.w());
  return theta / s * v;
}

template <typename T>
inline Vec3T<T> log(const Mat3T<T>& R) {
  return log_q<T>(Eigen::Quaternion<T>(R));
}

template <typename T>
inline Mat3T<T> right_jacobian(const Vec3T<T>& phi) {
  const So3Coefficients<T> k = so3_coefficients<T>(phi.squaredNorm());
  const Mat3T<T> K = hat<T>(phi);
  return Mat3T<T>::Identity() - k.b * K + k.c * K * K;
}

template <typename T>
inline Mat3T<T> right_jacobian_inverse(const Vec3T<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  const Mat3T<T> K = hat<T>(phi);
  if (theta_sq < kSeriesThetaSq) {  // 1/12 + t^2/720 + t^4/30240 + t^6/1209600
    const T t2 = theta_sq;
    return Mat3T<T>::Identity() + 0.5 * K +
           (1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 / 1209600.0))) * K * K;
  }
  const T theta = sqrt(theta_sq);
  const T c = 1.0 / theta_sq - (1.0 + cos(theta)) / (2.0 * theta * sin(theta));
  return Mat3T<T>::Identity() + 0.5 * K + c * K * K;
}

template <typename T>
inline Mat3T<T> left_jacobian(const Vec3T<T>& phi) {
  return right_jacobian<T>(-phi);
}
template <typename T>
inline Mat3T<T> left_jacobian_inverse(const Vec3T<T>& phi) {
  return right_jacobian_inverse<T>(-phi);
}

// ---- double: the library's path (the templates at T = double) ----------------------------------

inline Mat3 hat(const Vec3& v) { return hat<double>(v); }
inline Vec3 vee(const Mat3& m) { return vee<double>(m); }
inline Eigen::Quaterniond exp_q(const Vec3& phi) { return exp_q<double>(phi); }  // unit quaternion of Exp(phi)
inline Mat3 exp(const Vec3& phi) { return exp<double>(phi); }
inline Vec3 log_q(const Eigen::Quaterniond& q) { return log_q<double>(q); }  // angle in [0, pi]
inline Vec3 log(const Mat3& R) { return log<double>(R); }
inline Mat3 right_jacobian(const Vec3& phi) { return right_jacobian<double>(phi); }
inline Mat3 right_jacobian_inverse(const Vec3& phi) { return right_jacobian_inverse<double>(phi); }
inline Mat3 left_jacobian(const Vec3& phi) { return left_jacobian<double>(phi); }
inline Mat3 left_jacobian_inverse(const Vec3& phi) { return left_jacobian_inverse<double>(phi); }

// Angle of a rotation in radians.
inline double angle(const Eigen::Quaterniond& q) { return log_q(q).norm(); }

// Spherical interpolation q(a) * Exp(u * Log(q(a)^-1 q(b))), u in [0, 1].
inline Eigen::Quaterniond slerp(const Eigen::Quaterniond& qa, const Eigen::Quaterniond& qb, double u) {
  return (qa * exp_q(u * log_q(qa.conjugate() * qb))).normalized();
}

}  // namespace camimu::lie
