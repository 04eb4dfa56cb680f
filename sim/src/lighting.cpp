#include "homing/sim/lighting.hpp"

#include <fmt/format.h>

#include <cmath>

namespace homing::sim {

std::expected<void, core::InputError> Lighting::Validate() const {
  if (!(ambient >= 0.0 && std::isfinite(ambient)))
    return std::unexpected(core::FieldError("ambient", fmt::format("must be >= 0 (got {})", ambient)));
  for (std::size_t i = 0; i < suns.size(); ++i) {
    if (std::abs(suns[i].direction_w.norm() - 1.0) > 1e-6)
      return std::unexpected(core::FieldError(fmt::format("suns[{}].direction", i), "must be a unit vector"));
    if (!(suns[i].irradiance >= 0.0))
      return std::unexpected(core::FieldError(fmt::format("suns[{}].irradiance", i), "must be >= 0"));
  }
  for (std::size_t i = 0; i < spots.size(); ++i) {
    const SpotLight& s = spots[i];
    if (std::abs(s.axis_w.norm() - 1.0) > 1e-6)
      return std::unexpected(core::FieldError(fmt::format("spots[{}].axis", i), "must be a unit vector"));
    if (!(s.intensity >= 0.0))
      return std::unexpected(core::FieldError(fmt::format("spots[{}].intensity", i), "must be >= 0"));
    if (!(s.inner_half_angle_rad >= 0.0 && s.inner_half_angle_rad < s.outer_half_angle_rad)) {
      return std::unexpected(
          core::FieldError(fmt::format("spots[{}]", i), "need 0 <= inner_half_angle < outer_half_angle"));
    }
  }
  return {};
}

int LightingSchedule::IndexAt(double t_s) const {
  int k = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].start_s <= t_s) k = static_cast<int>(i);
  }
  return k;
}

const Lighting& LightingSchedule::At(double t_s) const { return entries.at(IndexAt(t_s)).lighting; }

}  // namespace homing::sim
