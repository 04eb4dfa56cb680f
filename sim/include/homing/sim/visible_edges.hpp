#pragma once
// Ground truth for trackers: which parts of a line model's segments are visible in a
// rendered frame, sampled along their projections, with exact hidden-surface removal by
// occlusion rays against the full mesh (models::RayScene::Visible).
#include <vector>

#include "homing/models/line_model.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/sim/renderer.hpp"

namespace homing::sim {

struct EdgeSample {
  int segment = 0;       // index into LineModel::Segments(), then Segments().size() + circle index
  core::Vec2 pixel;      // projection of the sample
  core::Vec3 point_w;    // the sample on the model, world frame
  bool visible = false;  // in the image, in front of the camera and not occluded
};

// Samples every segment and circle of `model` (attached to `object`, in its frame) every
// step_px pixels of its projection.
std::vector<EdgeSample> SampleModelEdges(const models::RayScene& scene, int object, const models::LineModel& model,
                                         const core::Camera& camera, const core::SE3& wMc, double step_px = 1.0);

}  // namespace homing::sim
