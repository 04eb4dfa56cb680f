#include "homing/core/so3.hpp"

#include <algorithm>
#include <cmath>

#include "homing/core/svd.hpp"

namespace homing::core {
namespace {
constexpr double kSmallAngle = 1e-6;

Vec3 Vee(const Mat3& S) { return Vec3(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1)); }
}  // namespace

Mat3 Skew(const Vec3& w) {
  Mat3 S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

Mat3 ExpSO3(const Vec3& theta_u) {
  const double theta2 = theta_u.squaredNorm();
  const Mat3 W = Skew(theta_u);
  if (theta2 < kSmallAngle * kSmallAngle) {
    // Taylor series to second order; exact to machine precision in this range.
    return Mat3::Identity() + W + 0.5 * W * W;
  }
  const double theta = std::sqrt(theta2);
  return Mat3::Identity() + (std::sin(theta) / theta) * W + ((1.0 - std::cos(theta)) / theta2) * W * W;
}

Vec3 LogSO3(const Mat3& R) {
  const double cos_theta = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double theta = std::acos(cos_theta);
  const Vec3 v = Vee(R);  // = 2 sin(theta) u
  if (theta < kSmallAngle) {
    return 0.5 * v;  // sin(theta)/theta ~= 1
  }
  if (theta < 2.5) {
    return (theta / (2.0 * std::sin(theta))) * v;
  }
  // Near pi, sin(theta) is too small to divide by: read the axis from the symmetric
  // part, (R + R^T)/2 = cos(theta) I + (1 - cos(theta)) u u^T, and its sign from v.
  const Mat3 uuT = (0.5 * (R + R.transpose()) - cos_theta * Mat3::Identity()) / (1.0 - cos_theta);
  int k = 0;
  uuT.diagonal().maxCoeff(&k);
  Vec3 u = uuT.col(k) / std::sqrt(std::max(uuT(k, k), 1e-300));
  u.normalize();
  if (u.dot(v) < 0.0) u = -u;
  return theta * u;
}

Mat3 RightJacobianSO3(const Vec3& phi) { return LeftJacobianSO3(-phi); }

Mat3 LeftJacobianSO3(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const Mat3 W = Skew(phi);
  if (theta2 < kSmallAngle * kSmallAngle) {
    return Mat3::Identity() + 0.5 * W + (1.0 / 6.0) * W * W;
  }
  const double theta = std::sqrt(theta2);
  return Mat3::Identity() + ((1.0 - std::cos(theta)) / theta2) * W +
         ((theta - std::sin(theta)) / (theta2 * theta)) * W * W;
}

Mat3 LeftJacobianInverseSO3(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const Mat3 W = Skew(phi);
  if (theta2 < kSmallAngle * kSmallAngle) {
    return Mat3::Identity() - 0.5 * W + (1.0 / 12.0) * W * W;
  }
  const double theta = std::sqrt(theta2);
  const double c = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Mat3::Identity() - 0.5 * W + c * W * W;
}

Mat3 NearestRotation(const Mat3& M) {
  const Svd3 svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

double RotationAngleBetween(const Mat3& R_a, const Mat3& R_b) { return LogSO3(R_a.transpose() * R_b).norm(); }

}  // namespace homing::core
