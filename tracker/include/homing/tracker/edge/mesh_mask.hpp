#pragma once
// The target's projection as an image mask, and the image's background levels: what both
// the silhouette start check (silhouette_check.hpp) and the silhouette modality
// (silhouette_modality.hpp) compare the image with.
#include <opencv2/core.hpp>

#include "homing/core/camera.hpp"
#include "homing/core/se3.hpp"
#include "homing/models/mesh.hpp"

namespace homing::tracker::edge {

// The triangles of the mesh projected at cMo, filled (CV_8U, 255 inside; 8-connected: a
// sub-pixel sliver still marks the pixels it crosses); a triangle reaching behind the
// camera is left out.
cv::Mat ProjectMeshMask(const cv::Size& size, const core::Camera& camera, const models::TriangleMesh& mesh_o,
                        const core::SE3& cMo);

struct BackgroundLevels {
  float black = 0.0f;   // the 1st percentile grey level
  float median = 0.0f;  // the median
  float noise = 0.0f;  // 1.4826 median absolute deviations about the median: the noise, where the pixels are background
  int pixels = 0;      // pixels measured
};

// gray: CV_32F, levels binned to whole grey levels in [0, 255]. exclude: empty, or CV_8U of
// gray's size whose non-zero pixels are left out (the target's projection, to measure the
// space around it).
BackgroundLevels MeasureBackground(const cv::Mat& gray, const cv::Mat& exclude = {});

}  // namespace homing::tracker::edge
