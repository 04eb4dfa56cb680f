#pragma once
// Capabilities a modality may offer the model tracker beyond its residuals (M3T keeps
// detectors and refiners beside its modalities the same way). The tracker asks a band's
// modalities for them by type, so a modality without them implements nothing empty.
#include <opencv2/core.hpp>

#include "homing/core/se3.hpp"

namespace homing::tracker {

// Where a frame's search for the pose starts from.
enum class SearchStart {
  kPrior,      // the first frame after Initialize: a prior that may be a few percent and degrees off
  kLastFrame,  // the last tracked pose or its prediction
};

// A search for the pose before the frame's correspondences (coarse to fine on a pyramid).
class PoseSearch {
 public:
  virtual ~PoseSearch() = default;
  // The pose to start the frame's update from (the given one where it has nothing to do).
  virtual core::SE3 Search(const cv::Mat& gray, const core::SE3& cMo, SearchStart from) = 0;
};

struct StartVerdict {
  bool passes = true;
  bool silhouette_failed = false;  // it failed on the silhouette, not (only) on the edges
  double score = -1.0;             // the check's own measure (e.g. a chamfer distance, px), -1 where it did not run
  double explained = -1.0;         // the fraction of the image's bright pixels on the target (-1: not measured)
};

// A check that a tracked pose from a start fits the image, so a wrong lock from a bad start
// is a loss, not a NORMAL frame; it runs until a frame after Initialize passes it.
class StartCheck {
 public:
  virtual ~StartCheck() = default;
  virtual StartVerdict CheckStart(const cv::Mat& gray, const core::SE3& cMo) const = 0;
  // The periodic check of a pose while tracking (health_policy.hpp, verify_every_frames):
  // the part of the start check cheap enough for every frame; by default all of it.
  virtual StartVerdict CheckTracked(const cv::Mat& gray, const core::SE3& cMo) const { return CheckStart(gray, cMo); }
};

}  // namespace homing::tracker
