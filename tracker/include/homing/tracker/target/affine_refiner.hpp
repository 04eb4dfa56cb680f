#pragma once
// The FDD's second stage (seed 000 section 5.4, "Match using Affine Tracker"): the NCC
// estimate refined by matching the *original* templates (fixed at designation, 40, 20
// and 10 px) under an affine warp with a brightness gain and offset, KLT-style
// Gauss-Newton on core's IRLS, multi-resolution (started at the pyramid level where the
// warp's scale is near 1, finished at full resolution). The largest template goes
// first and seeds the next; each stage is verified (its NCC must exceed the minimum and
// improve on the stage before, its point stay near the seed) and a failed stage falls
// back to the previous result (NCC's when the 40 px stage fails).
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"

namespace homing::tracker::target {

struct AffineRefinerParams {
  std::vector<int> template_sizes_px{40, 20, 10};  // largest first
  int max_iterations = 30;
  double min_ncc = 0.7;            // a stage's verified score
  double max_correction_px = 8.0;  // a stage may move the point this far from its seed
  int max_pyramid_level = 4;
};

// The original templates, cut once from the designation image around the target.
struct OriginalTemplates {
  std::vector<cv::Mat> patches;  // CV_32F, one per size, centred on the designated point
};
OriginalTemplates CutOriginalTemplates(const cv::Mat& image, const core::Vec2& center_px,
                                       const AffineRefinerParams& params);

struct AffineRefinement {
  int stages_passed = 0;  // 0: the seed stands
  core::Vec2 center_px = core::Vec2::Zero();
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();  // template offset -> image offset
  double ncc = -1.0;                                // of the last passed stage
};

// seed_px: the NCC point; A0: the predicted warp of the original templates into this image
// (the last refined warp composed with scale and roll, seed 001 eqs. 6-10, since then).
AffineRefinement RefineAffine(const cv::Mat& image, const OriginalTemplates& templates, const core::Vec2& seed_px,
                              const Eigen::Matrix2d& A0, const AffineRefinerParams& params = {});

}  // namespace homing::tracker::target
