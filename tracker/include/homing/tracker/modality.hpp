#pragma once
// A modality of the model tracker (model_tracker.hpp): a residual block (residual_block.hpp)
// with a per-frame lifecycle. Each frame the tracker asks every modality of the current
// model band to find its correspondences in the image at the predicted pose, the one
// optimizer refines the pose from all of their residuals, each modality then learns from
// the refined pose and reports what it found; the tracker's health policy
// (health_policy.hpp) reads the reports, never a modality's own state. Modalities are
// built by name from the registry (modality_registry.hpp).
#include <string>

#include <opencv2/core.hpp>

#include "homing/tracker/residual_block.hpp"

namespace homing::tracker {

// What a modality found this frame, in terms every modality can fill.
struct ModalityReport {
  std::string name;
  int candidates = 0;           // correspondences it looked for (edge sites sampled, points tracked)
  int dropped = 0;              // sampled, then dropped: the image shows no contrast there (edge sites)
  int used = 0;                 // correspondences it gave the update (sites matched, points kept)
  double found_fraction = 0.0;  // used / candidates where that means something, else 0
  // Its own minimum for a tracked frame is met (a fraction of sites found, a point count).
  bool enough = false;
  // It measures the pose against the model (edges), not only the motion since the last
  // frame (KLT points carry the estimate's own error forward): see health_policy.hpp.
  bool anchors_pose = false;
  // Its found fraction and minimum are a measure of the frame's health (false: it only adds
  // residuals, and the health policy leaves it out).
  bool health_measure = true;
  bool relearnt = false;  // it learnt its appearance (contrasts, templates) again this frame
};

class Modality : public ResidualBlock {
 public:
  // Finds this frame's correspondences (grey image, CV_32F) for the predicted pose cMo
  // and freezes them for the update iterations that follow; called once or more a frame.
  virtual void ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) = 0;
  // After the pose update: what the modality keeps for the next frame.
  virtual void EndFrame(const cv::Mat& image, const core::SE3& cMo) = 0;
  // Forgets what it learnt from past frames (a re-initialisation or a band switch).
  virtual void Reset() = 0;
  // What it found this frame (valid after EndFrame).
  virtual ModalityReport Report() const = 0;
};

}  // namespace homing::tracker
