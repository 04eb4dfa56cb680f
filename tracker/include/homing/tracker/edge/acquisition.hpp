#pragma once
// Acquisition from a coarse prior: the range known within some 20 %, the
// attitude within some 30 deg, the target anywhere in the image. The bearing comes from
// the image (the centroid of the pixels brighter than Otsu's threshold: a lit target on
// black space); hypotheses over attitude (a quasi-random ball of rotations about the
// target's centre) and range (a grid over the range interval) are drawn from the tracker's
// own line model (never from a render of the scene or the truth), each scored by the
// oriented chamfer distance of its projected edges to the image's edges over a small
// image-plane search; the best few distinct ones are refined by the tracker's own
// first-frame search (the next best, up to two rounds more, while none of them fits the image) and the best
// fit after refinement is kept, the tracker left initialised on it.
#include <optional>

#include <opencv2/core.hpp>

#include "homing/core/se3.hpp"
#include "homing/tracker/edge/edge_pyramid_modality.hpp"
#include "homing/tracker/edge/oriented_chamfer.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::tracker::edge {

struct AcquisitionParams {
  double range_uncertainty_pct = 20.0;     // the prior's range is within this of the truth
  double attitude_uncertainty_deg = 30.0;  // its attitude within this angle
  int attitude_samples = 400;              // rotations in the ball (plus the prior's own)
  int range_samples = 5;                   // ranges over the interval
  double shift_search_px = 16.0;           // image-plane search about the bearing, per hypothesis
  double sample_step_px = 8.0;             // site spacing when scoring a hypothesis
  int refine_best = 6;                     // distinct hypotheses refined by the tracker per round ...
  int refine_rounds = 3;                   // ... and rounds, the next only while none refined fits the image
  double acquired_max_score_px = 2.5;      // the refined fit's mean chamfer distance for success
  ChamferParams chamfer;
};

struct AcquisitionResult {
  core::SE3 cMo;          // the tracker's pose after acquisition
  bool acquired = false;  // tracked, and its edges fit the image (score <= acquired_max_score_px)
  double score_px = 0.0;  // mean oriented chamfer distance of the refined pose's visible edges
  double coverage = 0.0;  // their fraction within 2 px of an image edge of their orientation
  int hypotheses = 0;     // scored
  TrackResult track;      // the tracker's result on the image from the chosen pose
};

// The target's bearing in the image (centroid of the pixels above Otsu's threshold);
// nullopt when nothing stands out of the background.
std::optional<core::Vec2> BrightCentroid(const cv::Mat& gray);

// Acquires the target in `image` from the coarse prior; the tracker ends initialised on the
// chosen pose with the image tracked. The bands need the edge modality.
AcquisitionResult Acquire(ModelTracker& tracker, const cv::Mat& image, const core::SE3& prior_cMo,
                          const AcquisitionParams& params = {});

}  // namespace homing::tracker::edge
