#include "homing/tracker/target/rbf_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/core.h>
#include <opencv2/imgproc.hpp>

namespace homing::tracker::target {

std::expected<LostReaction, std::string> ParseLostReaction(const std::string& name) {
  for (LostReaction r : {LostReaction::kEnlargeSearch, LostReaction::kStop, LostReaction::kBackUp})
    if (name == ToString(r)) return r;
  return std::unexpected("unknown lost reaction '" + name + "' (one of: enlarge_search, stop, back_up)");
}

std::string_view ToString(LostReaction reaction) {
  switch (reaction) {
    case LostReaction::kEnlargeSearch:
      return "enlarge_search";
    case LostReaction::kStop:
      return "stop";
    case LostReaction::kBackUp:
      return "back_up";
  }
  return "?";
}

std::expected<void, core::InputError> RbfTrackerParams::Validate() const {
  if (roi_width_px < 4 || roi_height_px < 4 || roi_width_px > 128 || roi_height_px > 128)
    return std::unexpected(
        core::FieldError("roi", fmt::format("must be 4..128 px each way (got {}x{})", roi_width_px, roi_height_px)));
  if (search_radius_px < 1 || search_radius_px > 200)
    return std::unexpected(
        core::FieldError("search_radius_px", fmt::format("must be 1..200 (got {})", search_radius_px)));
  if (counter_example_px < 1 || counter_example_px > 100)
    return std::unexpected(
        core::FieldError("counter_example_px", fmt::format("must be 1..100 (got {})", counter_example_px)));
  if (weak_hits < 1 || strong_hits <= weak_hits || strong_hits > 100000)
    return std::unexpected(
        core::FieldError("need", fmt::format("1 <= weak_hits < strong_hits (got {}, {})", weak_hits, strong_hits)));
  if (!(enlarge_factor >= 1.0 && enlarge_factor <= 10.0))
    return std::unexpected(
        core::FieldError("enlarge_factor", fmt::format("must be in [1, 10] (got {})", enlarge_factor)));
  if (max_search_radius_px < search_radius_px || max_search_radius_px > 400)
    return std::unexpected(core::FieldError(
        "max_search_radius_px", fmt::format("must be in [search_radius_px, 400] (got {})", max_search_radius_px)));
  if (auto ok = network.Validate(); !ok) return std::unexpected(core::Within("network", ok.error()));
  return {};
}

bool RbfTracker::FeatureAt(const ProfileImage& image, int x, int y, std::vector<float>& out) const {
  const int w = params_.roi_width_px, h = params_.roi_height_px;
  if (x < 0 || y < 0 || x + w > image.cols() || y + h > image.rows()) return false;
  out.resize(static_cast<std::size_t>(w + h));  // the raw profiles' room; the feature is a prefix
  image.Extract(params_.extractor, x, y, w, h, out.data());
  out.resize(FeatureLength(params_.extractor, w, h));
  return true;
}

bool RbfTracker::Teach(const ProfileImage& image, int x, int y, bool even_if_recognized) {
  std::vector<float> v;
  if (!FeatureAt(image, x, y, v)) return false;
  // The automatic counter-examples first, so that the new neuron's field stops short of
  // them: the regions of the region of search at least counter_example_px away (every
  // other one of them beyond twice that: the field is set by the nearest in feature space).
  const int d = params_.counter_example_px, r = params_.search_radius_px;
  std::vector<float> c;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int ring = std::max(std::abs(dx), std::abs(dy));
      if (ring < d || (ring > 2 * d && (dx + dy) % 2 != 0)) continue;
      if (FeatureAt(image, x + dx, y + dy, c)) network_.CounterExample(c);
    }
  return network_.Learn(v, 1, even_if_recognized);
}

std::expected<RbfTracker, std::string> RbfTracker::Start(const cv::Mat& grey, const core::Vec2& center_px,
                                                         const RbfTrackerParams& params) {
  if (auto ok = params.Validate(); !ok) return std::unexpected(ok.error().ToString());
  if (grey.empty() || grey.channels() != 1) return std::unexpected(std::string("a single-channel frame is needed"));
  RbfTracker t(params);
  const ProfileImage image(grey);
  const core::Vec2 corner = center_px - t.HalfRegion();
  const int x = static_cast<int>(std::lround(corner.x())), y = static_cast<int>(std::lround(corner.y()));
  if (!t.Teach(image, x, y, false)) return std::unexpected(std::string("the region of interest leaves the frame"));
  t.center_px_ = core::Vec2(x, y) + t.HalfRegion();
  t.offset_px_ = center_px - t.center_px_;
  t.radius_px_ = params.search_radius_px;
  return t;
}

namespace {

// The responses of every region of a (2r + 1)^2 search, the strongest's index (-1: none).
struct Search {
  int side = 0, best = -1;
  std::vector<RbfNetwork::Response> response;
  std::optional<double> Ratio(int i, int j) const {
    if (i < 0 || j < 0 || i >= side || j >= side || response[j * side + i].firing == 0) return std::nullopt;
    return response[j * side + i].best_ratio;
  }
};

// A parabola's vertex through three ratios (the middle the least), within half a pixel.
double Vertex(std::optional<double> lo, double mid, std::optional<double> hi) {
  if (!lo || !hi) return 0.0;
  const double curvature = *lo - 2.0 * mid + *hi;
  return curvature > 1e-9 ? std::clamp(0.5 * (*lo - *hi) / curvature, -0.5, 0.5) : 0.0;
}

// The frame reduced by the target's growth, so that its regions look as designated.
cv::Mat Reduced(const cv::Mat& grey, double s) {
  if (s <= 1.0) return grey;
  cv::Mat reduced;
  cv::resize(grey, reduced, cv::Size(), 1.0 / s, 1.0 / s, cv::INTER_AREA);
  return reduced;
}

// Unknown (not finite) or shrinking scales read as 1: the network never sees an enlarged frame.
double ClampScale(double s) { return std::isfinite(s) ? std::clamp(s, 1.0, 8.0) : 1.0; }

}  // namespace

RbfFrame::RbfFrame(const cv::Mat& grey, double s) : scale(ClampScale(s)), image(Reduced(grey, ClampScale(s))) {}

RbfUpdate RbfTracker::Update(const RbfFrame& frame) {
  const ProfileImage& image = frame.image;
  const double s = frame.scale;
  RbfUpdate u;
  u.search_radius_px = radius_px_, u.reaction = params_.lost_reaction;
  const core::Vec2 corner = (center_px_ + core::Vec2::Constant(0.5)) / s - core::Vec2::Constant(0.5) - HalfRegion();
  const int x0 = static_cast<int>(std::lround(corner.x())) - radius_px_;
  const int y0 = static_cast<int>(std::lround(corner.y())) - radius_px_;
  Search search{2 * radius_px_ + 1, -1, {}};
  search.response.resize(static_cast<std::size_t>(search.side) * search.side);
  std::vector<float> v;
  for (int j = 0; j < search.side; ++j)
    for (int i = 0; i < search.side; ++i) {
      if (!FeatureAt(image, x0 + i, y0 + j, v)) continue;
      const auto r = network_.Respond(v.data(), 1);
      search.response[j * search.side + i] = r;
      u.hits += r.firing > 0, u.firing_neurons += r.firing;
      if (r.firing > 0 && (search.best < 0 || r.best_ratio < search.response[search.best].best_ratio))
        search.best = j * search.side + i;
    }
  u.found = u.hits >= params_.weak_hits && search.best >= 0;
  if (!u.found) {
    if (params_.lost_reaction == LostReaction::kEnlargeSearch)
      radius_px_ =
          std::min(params_.max_search_radius_px, static_cast<int>(std::ceil(radius_px_ * params_.enlarge_factor)));
    u.center_px = center_px(), u.neurons = network_.Count(1);
    return u;
  }
  // The strongest response (the least distance over field), to subpixel by a parabola
  // through it and its neighbours each way where they fire.
  const int bi = search.best % search.side, bj = search.best / search.side;
  const double mid = search.response[search.best].best_ratio;
  const core::Vec2 found(x0 + bi + Vertex(search.Ratio(bi - 1, bj), mid, search.Ratio(bi + 1, bj)),
                         y0 + bj + Vertex(search.Ratio(bi, bj - 1), mid, search.Ratio(bi, bj + 1)));
  center_px_ = (found + HalfRegion() + core::Vec2::Constant(0.5)) * s - core::Vec2::Constant(0.5);
  scale_ = s;
  radius_px_ = params_.search_radius_px;
  if (u.hits < params_.strong_hits)  // seed 003: between the thresholds, learn the new look
    u.learned = Teach(image, static_cast<int>(std::lround(found.x())), static_cast<int>(std::lround(found.y())), true);
  u.center_px = center_px(), u.neurons = network_.Count(1);
  return u;
}

}  // namespace homing::tracker::target
