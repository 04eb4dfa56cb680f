#pragma once
// The start check's second half: what the image shows must lie on the target at the pose.
// Against black space every pixel brighter than the black level by more than an edge's
// contrast is target (or its glare); at a wrong lock a part of them falls outside the
// target's projection, however many of the model's edges happen to lie on image edges.
// It needs no light and no appearance: only the mesh the tracker already has, and a dark
// background to tell the target from.
#include <optional>

#include <opencv2/core.hpp>

#include "homing/core/camera.hpp"
#include "homing/core/se3.hpp"
#include "homing/models/mesh.hpp"

namespace homing::tracker::edge {

struct SilhouetteFit {
  int bright_pixels = 0;   // pixels above the black level by min_contrast
  double explained = 0.0;  // the fraction of them within tolerance_px of the target's projection at cMo
};

// gray: CV_32F. The black level is the image's 1st percentile. The projection is the union
// of the mesh's triangles in front of the camera, each drawn however thin (a wing seen
// edge-on), grown by tolerance_px. Nullopt where the test says nothing: nothing bright, or
// no dark background (more than half the image bright: a scene, not space, or a target
// that fills the view, whose projection covers about everything).
std::optional<SilhouetteFit> FitSilhouette(const cv::Mat& gray, const core::Camera& camera,
                                           const models::TriangleMesh& mesh_o, const core::SE3& cMo,
                                           double min_contrast, int tolerance_px = 2);

}  // namespace homing::tracker::edge
