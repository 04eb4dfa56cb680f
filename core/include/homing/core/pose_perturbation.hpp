#pragma once
// An imperfect start: the first pose a tracker is given, off the truth by an
// exact translation (a percentage of the camera-target distance, seed 004's error
// measure) and an exact rotation, in directions drawn uniformly on the sphere. Draws are
// counter-based (seed, draw index), so a Monte Carlo run k sees the same start however
// the runs are scheduled.
#include <cstdint>
#include <expected>
#include <string>

#include "homing/core/camera.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/se3.hpp"

namespace homing::core {

struct InitialPoseError {
  double translation_pct = 0.0;  // |t error| / |t|, percent
  double rotation_deg = 0.0;     // angle of the rotation error
  std::uint64_t seed = 1;

  std::expected<void, core::InputError> Validate() const;
  bool IsZero() const { return translation_pct == 0.0 && rotation_deg == 0.0; }
};

// cMo off by the error's draw `draw`: the translation moved in the camera frame by
// translation_pct % of |t| along a uniform direction, the rotation turned about a
// uniform camera-frame axis through the object origin (cRo' = Exp(angle axis) cRo).
SE3 PerturbPose(const SE3& cMo, const InitialPoseError& error, std::uint64_t draw);

// A coarse prior for acquisition: the range off by up to range_pct (uniform),
// the attitude by up to attitude_deg (uniform in the ball of rotations), and, with
// anywhere_in_image, a bearing that says nothing of where the target is: a pixel drawn
// uniformly over the central 80 % of the image.
struct CoarsePrior {
  double range_pct = 20.0;
  double attitude_deg = 30.0;
  bool anywhere_in_image = true;
  std::uint64_t seed = 1;

  std::expected<void, core::InputError> Validate() const;
};
SE3 DrawCoarsePrior(const SE3& cMo, const Camera& camera, const CoarsePrior& prior, std::uint64_t draw);

}  // namespace homing::core
