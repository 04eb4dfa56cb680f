#pragma once
// Shared helpers for the core tests: fixed-seed random draws and finite differences.
#include <random>

#include "homing/core/types.hpp"

namespace homing::test {

inline core::Vec3 RandomVec3(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return core::Vec3(u(rng), u(rng), u(rng));
}

// Central-difference Jacobian of f: R^3 -> R^2.
template <typename F>
core::Mat23 NumericJacobian23(F f, const core::Vec3& x, double h = 1e-6) {
  core::Mat23 J;
  for (int k = 0; k < 3; ++k) {
    core::Vec3 d = core::Vec3::Zero();
    d[k] = h;
    J.col(k) = (f(x + d) - f(x - d)) / (2.0 * h);
  }
  return J;
}

}  // namespace homing::test
