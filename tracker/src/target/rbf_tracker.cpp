#include "homing/tracker/target/rbf_tracker.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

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

std::expected<void, std::string> RbfTrackerParams::Validate() const {
  if (roi_width_px < 4 || roi_height_px < 4 || roi_width_px > 128 || roi_height_px > 128)
    return std::unexpected(fmt::format("roi must be 4..128 px each way (got {}x{})", roi_width_px, roi_height_px));
  if (search_radius_px < 1 || search_radius_px > 200)
    return std::unexpected(fmt::format("search_radius_px must be 1..200 (got {})", search_radius_px));
  if (counter_example_px < 1 || counter_example_px > 100)
    return std::unexpected(fmt::format("counter_example_px must be 1..100 (got {})", counter_example_px));
  if (weak_hits < 1 || strong_hits <= weak_hits || strong_hits > 100000)
    return std::unexpected(fmt::format("need 1 <= weak_hits < strong_hits (got {}, {})", weak_hits, strong_hits));
  if (!(enlarge_factor >= 1.0 && enlarge_factor <= 10.0))
    return std::unexpected(fmt::format("enlarge_factor must be in [1, 10] (got {})", enlarge_factor));
  if (max_search_radius_px < search_radius_px || max_search_radius_px > 400)
    return std::unexpected(
        fmt::format("max_search_radius_px must be in [search_radius_px, 400] (got {})", max_search_radius_px));
  if (auto ok = network.Validate(); !ok) return std::unexpected("network: " + ok.error());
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
  if (auto ok = params.Validate(); !ok) return std::unexpected(ok.error());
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

RbfUpdate RbfTracker::Update(const cv::Mat& grey) {
  const ProfileImage image(grey);
  RbfUpdate u;
  u.search_radius_px = radius_px_, u.reaction = params_.lost_reaction;
  const core::Vec2 corner = center_px_ - HalfRegion();
  const int x0 = static_cast<int>(std::lround(corner.x())), y0 = static_cast<int>(std::lround(corner.y()));
  // Every region in the region of search: its response.
  const int side = 2 * radius_px_ + 1;
  std::vector<RbfNetwork::Response> response(static_cast<std::size_t>(side) * side);
  std::vector<float> v;
  int best = -1;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      if (!FeatureAt(image, x0 - radius_px_ + i, y0 - radius_px_ + j, v)) continue;
      const auto r = network_.Respond(v.data(), 1);
      response[j * side + i] = r;
      u.hits += r.firing, u.firing_positions += r.firing > 0;
      if (r.firing > 0 && (best < 0 || r.best_ratio < response[best].best_ratio)) best = j * side + i;
    }
  u.found = u.hits >= params_.weak_hits && best >= 0;
  if (!u.found) {
    if (params_.lost_reaction == LostReaction::kEnlargeSearch)
      radius_px_ =
          std::min(params_.max_search_radius_px, static_cast<int>(std::ceil(radius_px_ * params_.enlarge_factor)));
    u.center_px = center_px(), u.neurons = network_.Count(1);
    return u;
  }
  // The firing positions within the counter-examples' distance of the strongest, averaged
  // with weights 1 - distance / field: the response's centre.
  const int bi = best % side, bj = best / side, reach = params_.counter_example_px;
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (int j = std::max(0, bj - reach); j <= std::min(side - 1, bj + reach); ++j)
    for (int i = std::max(0, bi - reach); i <= std::min(side - 1, bi + reach); ++i) {
      const auto& r = response[j * side + i];
      if (r.firing == 0) continue;
      const double w = std::max(1e-6, 1.0 - double(r.best_ratio));
      sw += w, sx += w * i, sy += w * j;
    }
  const core::Vec2 corner_px(x0 - radius_px_ + sx / sw, y0 - radius_px_ + sy / sw);
  center_px_ = corner_px + HalfRegion();
  radius_px_ = params_.search_radius_px;
  if (u.hits < params_.strong_hits)  // seed 003: between the thresholds, learn the new look
    u.learned =
        Teach(image, static_cast<int>(std::lround(corner_px.x())), static_cast<int>(std::lround(corner_px.y())), true);
  u.center_px = center_px(), u.neurons = network_.Count(1);
  return u;
}

}  // namespace homing::tracker::target
