#include "homing/core/pose_perturbation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "homing/core/so3.hpp"

namespace homing::core {
namespace {

// splitmix64: a counter-based stream, one per (seed, draw).
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double Uniform(std::uint64_t& state) {  // in [0, 1)
  state = Mix(state);
  return double(state >> 11) * (1.0 / 9007199254740992.0);
}

// A direction uniform on the unit sphere (Archimedes: z uniform in [-1, 1]).
Vec3 UniformDirection(std::uint64_t& state) {
  const double z = 2.0 * Uniform(state) - 1.0, phi = 2.0 * std::numbers::pi * Uniform(state);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

}  // namespace

std::expected<void, core::InputError> InitialPoseError::Validate() const {
  if (!(translation_pct >= 0.0 && translation_pct <= 100.0))
    return std::unexpected(
        core::FieldError("translation_pct", fmt::format("must be in [0, 100] (got {})", translation_pct)));
  if (!(rotation_deg >= 0.0 && rotation_deg <= 180.0))
    return std::unexpected(core::FieldError("rotation_deg", fmt::format("must be in [0, 180] (got {})", rotation_deg)));
  return {};
}

SE3 PerturbPose(const SE3& cMo, const InitialPoseError& error, std::uint64_t draw) {
  std::uint64_t state = Mix(error.seed) ^ Mix(draw + 0x5851F42D4C957F2Dull);
  const Vec3 t_dir = UniformDirection(state), axis = UniformDirection(state);
  const Vec3 t = cMo.translation() + (error.translation_pct / 100.0) * cMo.translation().norm() * t_dir;
  const Mat3 R = ExpSO3(error.rotation_deg * std::numbers::pi / 180.0 * axis) * cMo.rotation();
  return SE3(R, t);
}

std::expected<void, core::InputError> CoarsePrior::Validate() const {
  if (!(range_pct >= 0.0 && range_pct < 100.0))
    return std::unexpected(core::FieldError("range_pct", fmt::format("must be in [0, 100) (got {})", range_pct)));
  if (!(attitude_deg >= 0.0 && attitude_deg <= 180.0))
    return std::unexpected(core::FieldError("attitude_deg", fmt::format("must be in [0, 180] (got {})", attitude_deg)));
  return {};
}

SE3 DrawCoarsePrior(const SE3& cMo, const Camera& camera, const CoarsePrior& prior, std::uint64_t draw) {
  std::uint64_t state = Mix(prior.seed ^ 0xC0A25EULL) ^ Mix(draw + 0x2545F4914F6CDD1Dull);
  const double range = cMo.translation().norm() * (1.0 + (2.0 * Uniform(state) - 1.0) * prior.range_pct / 100.0);
  const double angle = prior.attitude_deg * std::numbers::pi / 180.0 * std::cbrt(Uniform(state));
  const Mat3 R = ExpSO3(angle * UniformDirection(state)) * cMo.rotation();
  Vec3 bearing = cMo.translation().normalized();
  if (prior.anywhere_in_image) {
    const double u = (0.1 + 0.8 * Uniform(state)) * camera.width_px(),
                 v = (0.1 + 0.8 * Uniform(state)) * camera.height_px();
    if (const auto ray = camera.Unproject(Vec2(u, v))) bearing = ray->direction.normalized();
  }
  return SE3(R, range * bearing);
}

}  // namespace homing::core
