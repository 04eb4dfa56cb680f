#include "homing/tracker/vo/features.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <opencv2/imgproc.hpp>

namespace homing::tracker::vo {

std::expected<void, core::InputError> FeatureParams::Validate() const {
  if (grid_cols < 1 || grid_rows < 1 || grid_cols > 64 || grid_rows > 64)
    return std::unexpected(
        core::FieldError("grid", fmt::format("must be 1..64 blocks each way (got {}x{})", grid_cols, grid_rows)));
  if (per_block < 1 || per_block > 64)
    return std::unexpected(core::FieldError("per_block", fmt::format("must be 1..64 (got {})", per_block)));
  if (!(quality > 0.0 && quality < 1.0))
    return std::unexpected(core::FieldError("quality", fmt::format("must be in (0, 1) (got {})", quality)));
  if (!(min_separation_px >= 0.0 && min_separation_px <= 500.0))
    return std::unexpected(
        core::FieldError("min_separation_px", fmt::format("must be in [0, 500] (got {})", min_separation_px)));
  if (border_px < 0 || border_px > 500)
    return std::unexpected(core::FieldError("border_px", fmt::format("must be 0..500 (got {})", border_px)));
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

// The half-resolution pixels whose full-resolution centre falls in block (bx, by).
cv::Rect HalfBlock(const cv::Size& full, const cv::Size& half, const FeatureParams& params, int bx, int by) {
  auto first = [](int b, int blocks, int n) {  // the first x with int((2x + 0.5) blocks / n) >= b
    int x = std::max(0, int(std::floor((double(b) * n / blocks - 0.5) / 2.0)) - 1);
    while (int((2.0 * x + 0.5) * blocks / n) < b) ++x;
    return x;
  };
  const int x0 = first(bx, params.grid_cols, full.width), x1 = first(bx + 1, params.grid_cols, full.width);
  const int y0 = first(by, params.grid_rows, full.height), y1 = first(by + 1, params.grid_rows, full.height);
  return cv::Rect(x0, y0, x1 - x0, y1 - y0) & cv::Rect(0, 0, half.width, half.height);
}

// The local maxima (3x3) of the interest inside one block, none on the half image's edge.
void BlockMaxima(const cv::Mat& half, const cv::Rect& block, const cv::Size& full, double border,
                 std::vector<Candidate>& out, float& strongest) {
  const cv::Rect grown =
      cv::Rect(block.x - 2, block.y - 2, block.width + 4, block.height + 4) & cv::Rect(0, 0, half.cols, half.rows);
  cv::Mat interest, dilated;
  cv::cornerMinEigenVal(half(grown), interest, 3, 3);  // the ROI's neighbours are read: as on the whole image
  cv::dilate(interest, dilated, cv::Mat());
  for (int y = std::max(block.y, 1); y < std::min(block.br().y, half.rows - 1); ++y) {
    const float* v = interest.ptr<float>(y - grown.y) - grown.x;
    const float* d = dilated.ptr<float>(y - grown.y) - grown.x;
    for (int x = std::max(block.x, 1); x < std::min(block.br().x, half.cols - 1); ++x) {
      if (!(v[x] > 0.0f) || v[x] < d[x]) continue;
      const core::Vec2 px(2.0 * x + 0.5, 2.0 * y + 0.5);  // the half-resolution pixel's centre
      if (px.x() < border || px.y() < border || px.x() > full.width - 1 - border || px.y() > full.height - 1 - border)
        continue;
      out.push_back({v[x], px});
      strongest = std::max(strongest, v[x]);
    }
  }
}

}  // namespace

std::vector<core::Vec2> DetectFeatures(const cv::Mat& image, const FeatureParams& params,
                                       const std::vector<core::Vec2>& occupied) {
  cv::Mat half;
  cv::pyrDown(image, half);
  const int blocks = params.grid_cols * params.grid_rows;
  std::vector<int> held(blocks, 0);
  for (const core::Vec2& p : occupied) {
    const int bx = std::clamp(int(p.x() * params.grid_cols / image.cols), 0, params.grid_cols - 1);
    const int by = std::clamp(int(p.y() * params.grid_rows / image.rows), 0, params.grid_rows - 1);
    ++held[by * params.grid_cols + bx];
  }
  // The interest only where a block is short of points (a keyframe's top-up leaves most
  // blocks full).
  std::vector<std::vector<Candidate>> in_block(blocks);
  float strongest = 0.0f;
  for (int b = 0; b < blocks; ++b) {
    if (held[b] >= params.per_block) continue;
    const cv::Rect block = HalfBlock(image.size(), half.size(), params, b % params.grid_cols, b / params.grid_cols);
    if (!block.empty()) BlockMaxima(half, block, image.size(), params.border_px, in_block[b], strongest);
  }
  const float floor_interest = static_cast<float>(params.quality * strongest);
  std::vector<core::Vec2> out;
  for (int b = 0; b < blocks; ++b) {
    auto& c = in_block[b];
    std::ranges::sort(c, [](const Candidate& a, const Candidate& d) { return a.interest > d.interest; });
    std::vector<core::Vec2> kept;
    for (const Candidate& k : c) {
      if (held[b] + static_cast<int>(kept.size()) >= params.per_block || !(k.interest > floor_interest)) break;
      if (FarFrom(k.px, kept, params.min_separation_px) && FarFrom(k.px, occupied, params.min_separation_px))
        kept.push_back(k.px);
    }
    out.insert(out.end(), kept.begin(), kept.end());
  }
  return out;
}

}  // namespace homing::tracker::vo
