#pragma once
// Fixed-size Eigen aliases used across homing. Eigen is the math type.
#include <numbers>

#include <Eigen/Dense>

namespace homing::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat26 = Eigen::Matrix<double, 2, 6>;

// A twist (v, w): linear velocity first, then angular velocity, as in ViSP's
// vpColVector velocity convention and vpExponentialMap.
using Twist = Vec6;

// One degree in radians: angle_rad = angle_deg * kDeg, angle_deg = angle_rad / kDeg.
inline constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace homing::core
