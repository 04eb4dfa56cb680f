#pragma once
// The oriented chamfer distance of a model's projected edges to an image's edges: the
// image's Canny edges split by the direction of their gradient into bins, one truncated
// distance transform per bin (truncated_distance.hpp) (each holding its neighbours too, so a site matches an image
// edge within about +-1.5 bins of its own normal); a model site scores the distance to the
// nearest image edge of its orientation, truncated. Scores hypotheses in acquisition and
// the tracked pose's fit.
#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"
#include "homing/tracker/edge/edge_modality.hpp"

namespace homing::tracker::edge {

struct ChamferParams {
  // On the stretched 8-bit image, after a 3x3 blur (Sobel units). Low enough that a dark
  // panel against space, blurred by the optics, shows an edge where moving_edge.hpp's
  // Observable expects one; high enough that sensor noise and film texture do not fill the
  // map, so that a pose 5 % off still scores badly (fitted on the tuning split under
  // realistic.yaml's lens and blur; 10 / 30 accepted as many, but passed such a pose).
  double canny_low = 15.0, canny_high = 40.0;
  double truncation_px = 10.0;  // a site farther than this from any edge scores this
  int max_edge_points = 150;    // image edge pixels kept for the reverse score
};

class OrientedChamfer {
 public:
  static constexpr int kBins = 8;  // over 180 deg: 22.5 deg each
  // gray: CV_8U or CV_32F (0..255).
  explicit OrientedChamfer(const cv::Mat& gray, const ChamferParams& params = {});
  // Its buffers are reused by Rebuild, so a copy would share them: moved only.
  OrientedChamfer(const OrientedChamfer&) = delete;
  OrientedChamfer& operator=(const OrientedChamfer&) = delete;
  OrientedChamfer(OrientedChamfer&&) = default;
  OrientedChamfer& operator=(OrientedChamfer&&) = default;
  // The same chamfer of another image, in the buffers of the last (a frame loop's first
  // frame then touches no new memory: on a virtual machine the page faults of fresh buffers
  // were most of its cost).
  void Rebuild(const cv::Mat& gray);

  // Sites reduced to what a score reads (pixel, orientation bin), for scoring them at many shifts.
  struct Prepared {
    std::vector<Eigen::Vector2f> pixel;
    std::vector<int> bin;
  };
  static Prepared Prepare(const std::vector<EdgeSite>& sites);
  // Mean truncated distance (px) of the sites, shifted by `shift_px`, to an image edge of
  // their orientation; a site outside the image scores the truncation. Empty: truncation.
  double Score(const Prepared& sites, const core::Vec2& shift_px = core::Vec2::Zero()) const;
  double Score(const std::vector<EdgeSite>& sites) const { return Score(Prepare(sites)); }
  // The other way round: the mean truncated distance of the image's edge pixels (an even
  // subsample of at most max_edge_points) to the nearest site of their orientation. A
  // hypothesis that leaves image edges unexplained (a face turned away, a part missed)
  // scores badly here, however well its own few sites lie.
  double ReverseScore(const Prepared& sites, const core::Vec2& shift_px = core::Vec2::Zero()) const;
  // The fraction of the sites with an oriented image edge within tolerance_px.
  double Coverage(const std::vector<EdgeSite>& sites, double tolerance_px) const;
  double truncation_px() const { return params_.truncation_px; }

 private:
  float Distance(float x, float y, int bin) const;
  void Stretch(const cv::Mat& gray);  // into buffers_.g8

  struct Buffers {
    cv::Mat g32, hist, g8, blurred, edges, gx, gy, column;
    std::array<cv::Mat, kBins> free;
    std::vector<cv::Point> on;
  };

  ChamferParams params_;
  std::array<cv::Mat, kBins> distance_;  // CV_32F, px to the nearest edge of bin b (or its neighbours)
  Prepared edge_points_;                 // the image's edge pixels, subsampled
  Buffers buffers_;
};

}  // namespace homing::tracker::edge
