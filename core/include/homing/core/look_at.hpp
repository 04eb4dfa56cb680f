#pragma once
// The pose of a camera (x right, y down, z forward) at `eye` looking at `target`, with the
// image's up roughly along `up` (its y axis points away from `up`). Returns wMc.
#include "homing/core/se3.hpp"

namespace homing::core {

inline SE3 LookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 z = (target - eye).normalized();
  const Vec3 x = z.cross(up).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return SE3(R, eye);
}

}  // namespace homing::core
