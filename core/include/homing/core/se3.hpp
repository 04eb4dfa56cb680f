#pragma once
// Rigid transforms as a value type. Frame convention (core/README.md): aMb maps
// coordinates of a point from frame b to frame a, p_a = aMb * p_b, so cMo is the
// object's pose in the camera frame and aMc = aMb * bMc. Twists are (v, w).
#include <expected>
#include <string>

#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"

namespace homing::core {

class SE3 {
 public:
  // Identity.
  SE3();
  // From a rotation and a translation. The rotation is taken as given; use
  // FromMatrix() for input that must be checked.
  SE3(const Mat3& R, const Vec3& t);

  static SE3 Identity() { return SE3(); }
  // From theta-u (angle-axis) rotation and translation.
  static SE3 FromThetaU(const Vec3& t, const Vec3& theta_u);
  // From a 4x4 homogeneous matrix; fails (naming the defect) if the rotation block is
  // not orthonormal within tolerance, the last row is not (0 0 0 1), or any entry is
  // not finite.
  static std::expected<SE3, std::string> FromMatrix(const Mat4& M, double tolerance = 1e-6);

  // Exponential map of a twist xi = (rho, phi): exact SE(3) exponential, the same map
  // as ViSP's vpExponentialMap::direct(v, 1). If J_out_xi is given it receives the
  // right Jacobian: Exp(xi + d) ~= Exp(xi) Exp(J d).
  static SE3 Exp(const Twist& xi, Mat6* J_out_xi = nullptr);
  // Logarithm: the twist xi with Exp(xi) == *this.
  Twist Log() const;

  SE3 Inverse() const;
  SE3 Compose(const SE3& other) const { return *this * other; }
  SE3 operator*(const SE3& other) const;
  // Transforms a point: R p + t. If J_out_xi is given, it receives the Jacobian of
  // the result with respect to a left perturbation Exp(d) * this (2nd argument
  // order: d = (rho, phi)), i.e. [I, -[R p + t]x].
  Vec3 Act(const Vec3& p, Eigen::Matrix<double, 3, 6>* J_out_xi = nullptr) const;
  Vec3 operator*(const Vec3& p) const { return R_ * p + t_; }

  // Adjoint for (v, w) twists: Exp(Adj * xi) == this * Exp(xi) * this^-1.
  Mat6 Adjoint() const;

  const Mat3& rotation() const { return R_; }
  const Vec3& translation() const { return t_; }
  Vec3 ThetaU() const { return LogSO3(R_); }
  Mat4 Matrix() const;

  bool IsApprox(const SE3& other, double tolerance = 1e-9) const;

 private:
  Mat3 R_;
  Vec3 t_;
};

// Geodesic interpolation a * Exp(s * Log(a^-1 b)), s in [0, 1].
SE3 Interpolate(const SE3& a, const SE3& b, double s);

// Rotation about the translation decoupled interpolation (slerp on rotation, lerp on
// translation), often what a scripted camera trajectory wants.
SE3 InterpolateDecoupled(const SE3& a, const SE3& b, double s);

// Pose error split into a translation norm and a rotation angle.
struct PoseError {
  double translation_m = 0.0;
  double rotation_rad = 0.0;
};
PoseError PoseDifference(const SE3& estimated, const SE3& truth);

}  // namespace homing::core
