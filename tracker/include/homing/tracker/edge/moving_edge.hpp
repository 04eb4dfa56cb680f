#pragma once
// The moving-edge search of seed 004 Fig. 3: from a site on a projected model edge, search
// +-R px along the edge normal for image edges whose gradient sign and magnitude agree
// with the site's previous match, each located to subpixel precision. The strongest is
// the maximum-likelihood edge of the seed; the next strongest are kept as hypotheses, and
// the pose update uses whichever lies nearest the current projection (a weak true edge
// next to a strong clutter edge, e.g. a low-contrast crease beside an antenna rim, then
// still pulls the pose to the right place).
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"
#include "homing/tracker/edge/edge_params.hpp"

namespace homing::tracker::edge {

struct EdgeMatch {
  double offset_px = 0.0;  // along the normal from the site
  double contrast = 0.0;   // signed gradient along the normal at the match
};

// The search along one site's normal: its matches and the range of grey levels its
// profile spans (max - min of the mask-averaged samples over +-(R + 2) px), which says
// whether any edge could be found there at all.
struct EdgeProfileSearch {
  std::vector<EdgeMatch> matches;
  double profile_range = 0.0;
  bool in_image = false;  // the whole profile lies inside the image
};

// A site can show a moving edge only where its profile spans at least twice the
// detection threshold: a step of contrast C gives a central-difference peak of at most
// C / 2. A site below that (a near-black panel against black space, an edge between two
// faces shaded alike) has nothing to find, at any pose the search could reach.
inline bool Observable(const EdgeProfileSearch& s, const EdgeTrackerParams& p) {
  return !s.in_image || s.profile_range >= 2.0 * p.min_contrast;
}

EdgeProfileSearch SearchEdgeProfile(const cv::Mat& image, const core::Vec2& site, const core::Vec2& unit_normal,
                                    int range_px, double expected_contrast, const EdgeTrackerParams& params,
                                    int max_hypotheses);

// image: CV_32F grey levels. expected_contrast: the site's last contrast, or 0 for the
// first search (then only the threshold applies). At most `max_hypotheses` matches,
// strongest first; empty when none passes the tests.
std::vector<EdgeMatch> SearchMovingEdges(const cv::Mat& image, const core::Vec2& site, const core::Vec2& unit_normal,
                                         int range_px, double expected_contrast, const EdgeTrackerParams& params,
                                         int max_hypotheses);
// The strongest match alone.
std::optional<EdgeMatch> SearchMovingEdge(const cv::Mat& image, const core::Vec2& site, const core::Vec2& unit_normal,
                                          int range_px, double expected_contrast, const EdgeTrackerParams& params);

// Bilinear grey level at a subpixel location (x column, y row); NaN outside.
float SampleBilinear(const cv::Mat& image, double x, double y);

}  // namespace homing::tracker::edge
