#pragma once
// A small modality that lives outside tracker/ (the test tree), registered by name
// through the registry only: known fiducial points on the target (object frame) and
// their measured pixels, as a marker detector would give them. Its residuals are the
// reprojection errors (px, 2 per fiducial). The measurements are set by the test.
#include <vector>

#include "homing/core/types.hpp"

namespace homing::test_modalities {

struct Fiducial {
  core::Vec3 point_o;
  core::Vec2 pixel;
};

// What the registered "fiducials" modality sees in the next frames.
void SetFiducials(std::vector<Fiducial> fiducials);
// The number of times a "fiducials" modality's ComputeCorrespondences ran.
int FiducialSearches();

}  // namespace homing::test_modalities
