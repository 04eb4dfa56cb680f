#include "homing/tracker/edge/silhouette_check.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "homing/tracker/edge/mesh_mask.hpp"

namespace homing::tracker::edge {
namespace {

// At most half the sampled pixels above the samples' black level by min_contrast.
bool DarkBackground(const cv::Mat& gray, double min_contrast) {
  constexpr int kStride = 4;
  std::array<int, 256> hist{};
  int count = 0;
  for (int y = 0; y < gray.rows; y += kStride) {
    const float* row = gray.ptr<float>(y);
    for (int x = 0; x < gray.cols; x += kStride) ++hist[std::clamp(static_cast<int>(row[x]), 0, 255)], ++count;
  }
  int cumulative = 0, black = 255;
  for (int v = 0; v < 256; ++v)
    if ((cumulative += hist[v]) >= 0.01 * count) {
      black = v;
      break;
    }
  int bright = 0;
  for (int v = 0; v < 256; ++v) bright += v > black + min_contrast ? hist[v] : 0;
  return 2 * bright <= count;
}

}  // namespace

std::optional<SilhouetteFit> FitSilhouette(const cv::Mat& gray, const core::Camera& camera,
                                           const models::TriangleMesh& mesh_o, const core::SE3& cMo,
                                           double min_contrast, int tolerance_px) {
  // A scene, not space, is told from every 4th pixel of every 4th row (a sixteenth of the
  // cost): the test says nothing there, and most frames of a recorded scene are such.
  if (!DarkBackground(gray, min_contrast)) return std::nullopt;
  const float level = MeasureBackground(gray).black + static_cast<float>(min_contrast);
  cv::Mat mask = ProjectMeshMask(gray.size(), camera, mesh_o, cMo);
  if (tolerance_px > 0)
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, {2 * tolerance_px + 1, 2 * tolerance_px + 1}));
  SilhouetteFit fit;
  int inside = 0;
  for (int y = 0; y < gray.rows; ++y) {
    const float* row = gray.ptr<float>(y);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < gray.cols; ++x) {
      if (!(row[x] > level)) continue;
      ++fit.bright_pixels;
      inside += m[x] != 0;
    }
  }
  if (fit.bright_pixels == 0 || 2 * static_cast<std::size_t>(fit.bright_pixels) > gray.total()) return std::nullopt;
  fit.explained = static_cast<double>(inside) / fit.bright_pixels;
  return fit;
}

}  // namespace homing::tracker::edge
