#pragma once
// Rotations: skew matrices, the SO(3) exponential and logarithm on theta-u vectors
// (angle-axis, theta times unit axis), and their Jacobians.
#include "homing/core/types.hpp"

namespace homing::core {

// [w]x such that [w]x v = w x v.
Mat3 Skew(const Vec3& w);

// R = exp([theta_u]x) (Rodrigues). Exact for all angles.
Mat3 ExpSO3(const Vec3& theta_u);

// theta_u = log(R), with theta in [0, pi]. Robust near 0 and near pi.
// R must be a rotation matrix (orthonormal, det +1).
Vec3 LogSO3(const Mat3& R);

// Right Jacobian Jr(phi): exp(phi + d) ~= exp(phi) exp(Jr(phi) d).
Mat3 RightJacobianSO3(const Vec3& phi);
// Left Jacobian Jl(phi) = Jr(-phi): exp(phi + d) ~= exp(Jl(phi) d) exp(phi).
Mat3 LeftJacobianSO3(const Vec3& phi);
// Inverse of the left Jacobian (closed form).
Mat3 LeftJacobianInverseSO3(const Vec3& phi);

// Nearest rotation matrix in the Frobenius sense (SVD projection, det +1).
Mat3 NearestRotation(const Mat3& M);

// Geodesic angle between two rotations, in radians, in [0, pi].
double RotationAngleBetween(const Mat3& R_a, const Mat3& R_b);

}  // namespace homing::core
