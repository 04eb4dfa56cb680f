#include "homing/tracker/vo/features.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <opencv2/imgproc.hpp>

namespace homing::tracker::vo {

std::expected<void, std::string> FeatureParams::Validate() const {
  if (grid_cols < 1 || grid_rows < 1 || grid_cols > 64 || grid_rows > 64)
    return std::unexpected(fmt::format("grid must be 1..64 blocks each way (got {}x{})", grid_cols, grid_rows));
  if (per_block < 1 || per_block > 64)
    return std::unexpected(fmt::format("per_block must be 1..64 (got {})", per_block));
  if (!(quality > 0.0 && quality < 1.0))
    return std::unexpected(fmt::format("quality must be in (0, 1) (got {})", quality));
  if (!(min_separation_px >= 0.0 && min_separation_px <= 500.0))
    return std::unexpected(fmt::format("min_separation_px must be in [0, 500] (got {})", min_separation_px));
  if (border_px < 0 || border_px > 500)
    return std::unexpected(fmt::format("border_px must be 0..500 (got {})", border_px));
  return {};
}

namespace {

struct Candidate {
  float interest;
  core::Vec2 px;
};

bool FarFrom(const core::Vec2& p, const std::vector<core::Vec2>& others, double d) {
  return std::ranges::none_of(others, [&](const core::Vec2& q) { return (p - q).squaredNorm() < d * d; });
}

}  // namespace

std::vector<core::Vec2> DetectFeatures(const cv::Mat& image, const FeatureParams& params,
                                       const std::vector<core::Vec2>& occupied) {
  cv::Mat half, interest;
  cv::pyrDown(image, half);
  cv::cornerMinEigenVal(half, interest, 3, 3);
  double strongest = 0.0;
  cv::minMaxLoc(interest, nullptr, &strongest);
  const float floor_interest = static_cast<float>(params.quality * strongest);
  // Local maxima of the half-resolution interest (3x3), sorted into their blocks.
  cv::Mat dilated;
  cv::dilate(interest, dilated, cv::Mat());
  const int blocks = params.grid_cols * params.grid_rows;
  std::vector<std::vector<Candidate>> in_block(blocks);
  const double border = params.border_px;
  for (int y = 1; y + 1 < interest.rows; ++y) {
    const float* v = interest.ptr<float>(y);
    const float* d = dilated.ptr<float>(y);
    for (int x = 1; x + 1 < interest.cols; ++x) {
      if (!(v[x] > floor_interest) || v[x] < d[x]) continue;
      const core::Vec2 px(2.0 * x + 0.5, 2.0 * y + 0.5);  // the half-resolution pixel's centre
      if (px.x() < border || px.y() < border || px.x() > image.cols - 1 - border || px.y() > image.rows - 1 - border)
        continue;
      const int bx = std::min(params.grid_cols - 1, int(px.x() * params.grid_cols / image.cols));
      const int by = std::min(params.grid_rows - 1, int(px.y() * params.grid_rows / image.rows));
      in_block[by * params.grid_cols + bx].push_back({v[x], px});
    }
  }
  std::vector<int> held(blocks, 0);
  for (const core::Vec2& p : occupied) {
    const int bx = std::clamp(int(p.x() * params.grid_cols / image.cols), 0, params.grid_cols - 1);
    const int by = std::clamp(int(p.y() * params.grid_rows / image.rows), 0, params.grid_rows - 1);
    ++held[by * params.grid_cols + bx];
  }
  std::vector<core::Vec2> out;
  for (int b = 0; b < blocks; ++b) {
    auto& c = in_block[b];
    std::ranges::sort(c, [](const Candidate& a, const Candidate& d) { return a.interest > d.interest; });
    std::vector<core::Vec2> kept;
    for (const Candidate& k : c) {
      if (held[b] + static_cast<int>(kept.size()) >= params.per_block) break;
      if (FarFrom(k.px, kept, params.min_separation_px) && FarFrom(k.px, occupied, params.min_separation_px))
        kept.push_back(k.px);
    }
    out.insert(out.end(), kept.begin(), kept.end());
  }
  return out;
}

}  // namespace homing::tracker::vo
