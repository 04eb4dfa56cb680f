#include "homing/core/se3.hpp"

#include <fmt/format.h>
#include <cmath>

namespace homing::core {
namespace {

// Barfoot's Q(rho, phi) block of the SE(3) left Jacobian, (rho, phi) ordering.
Mat3 BarfootQ(const Vec3& rho, const Vec3& phi) {
  const Mat3 P = Skew(phi);
  const Mat3 Rx = Skew(rho);
  const double theta2 = phi.squaredNorm();
  double c1, c2, c3;
  if (theta2 < 1e-10) {
    c1 = 1.0 / 6.0 - theta2 / 120.0;
    c2 = 1.0 / 24.0 - theta2 / 720.0;
    c3 = 1.0 / 120.0 - theta2 / 2520.0;
  } else {
    const double theta = std::sqrt(theta2);
    const double s = std::sin(theta), c = std::cos(theta);
    c1 = (theta - s) / (theta2 * theta);
    c2 = (theta2 + 2.0 * c - 2.0) / (2.0 * theta2 * theta2);
    c3 = (2.0 * theta - 3.0 * s + theta * c) / (2.0 * theta2 * theta2 * theta);
  }
  return 0.5 * Rx + c1 * (P * Rx + Rx * P + P * Rx * P) + c2 * (P * P * Rx + Rx * P * P - 3.0 * P * Rx * P) +
         c3 * (P * Rx * P * P + P * P * Rx * P);
}

}  // namespace

SE3::SE3() : R_(Mat3::Identity()), t_(Vec3::Zero()) {}
SE3::SE3(const Mat3& R, const Vec3& t) : R_(R), t_(t) {}

SE3 SE3::FromThetaU(const Vec3& t, const Vec3& theta_u) { return SE3(ExpSO3(theta_u), t); }

std::expected<SE3, std::string> SE3::FromMatrix(const Mat4& M, double tolerance) {
  if (!M.allFinite()) return std::unexpected(std::string("matrix has a non-finite entry"));
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tolerance) {
    return std::unexpected(std::string("last row is not (0 0 0 1)"));
  }
  const Mat3 R = M.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (ortho > tolerance) {
    return std::unexpected(fmt::format("rotation block is not orthonormal (max |R^T R - I| = {:.3g})", ortho));
  }
  if (R.determinant() < 0.0) return std::unexpected(std::string("rotation block has determinant -1 (a reflection)"));
  // Re-orthonormalise so that tolerance-level noise in files does not accumulate.
  return SE3(NearestRotation(R), M.topRightCorner<3, 1>());
}

SE3 SE3::Exp(const Twist& xi, Mat6* J_out_xi) {
  const Vec3 rho = xi.head<3>();
  const Vec3 phi = xi.tail<3>();
  if (J_out_xi != nullptr) {
    // Right Jacobian Jr(xi) = Jl(-xi).
    const Mat3 Jr = RightJacobianSO3(phi);
    J_out_xi->setZero();
    J_out_xi->topLeftCorner<3, 3>() = Jr;
    J_out_xi->bottomRightCorner<3, 3>() = Jr;
    J_out_xi->topRightCorner<3, 3>() = BarfootQ(-rho, -phi);
  }
  return SE3(ExpSO3(phi), LeftJacobianSO3(phi) * rho);
}

Twist SE3::Log() const {
  const Vec3 phi = LogSO3(R_);
  Twist xi;
  xi.head<3>() = LeftJacobianInverseSO3(phi) * t_;
  xi.tail<3>() = phi;
  return xi;
}

SE3 SE3::Inverse() const {
  const Mat3 Rt = R_.transpose();
  return SE3(Rt, -(Rt * t_));
}

SE3 SE3::operator*(const SE3& other) const { return SE3(R_ * other.R_, R_ * other.t_ + t_); }

Vec3 SE3::Act(const Vec3& p, Eigen::Matrix<double, 3, 6>* J_out_xi) const {
  const Vec3 q = R_ * p + t_;
  if (J_out_xi != nullptr) {
    J_out_xi->leftCols<3>().setIdentity();
    J_out_xi->rightCols<3>() = -Skew(q);
  }
  return q;
}

Mat6 SE3::Adjoint() const {
  Mat6 A = Mat6::Zero();
  A.topLeftCorner<3, 3>() = R_;
  A.bottomRightCorner<3, 3>() = R_;
  A.topRightCorner<3, 3>() = Skew(t_) * R_;
  return A;
}

Mat4 SE3::Matrix() const {
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = R_;
  M.topRightCorner<3, 1>() = t_;
  return M;
}

bool SE3::IsApprox(const SE3& other, double tolerance) const {
  return (t_ - other.t_).norm() <= tolerance && RotationAngleBetween(R_, other.R_) <= tolerance;
}

SE3 Interpolate(const SE3& a, const SE3& b, double s) { return a * SE3::Exp(s * (a.Inverse() * b).Log()); }

SE3 InterpolateDecoupled(const SE3& a, const SE3& b, double s) {
  const Mat3 R = a.rotation() * ExpSO3(s * LogSO3(a.rotation().transpose() * b.rotation()));
  return SE3(R, (1.0 - s) * a.translation() + s * b.translation());
}

PoseError PoseDifference(const SE3& estimated, const SE3& truth) {
  return {(estimated.translation() - truth.translation()).norm(),
          RotationAngleBetween(estimated.rotation(), truth.rotation())};
}

}  // namespace homing::core
