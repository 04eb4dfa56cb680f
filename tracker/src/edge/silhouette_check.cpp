#include "homing/tracker/edge/silhouette_check.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace homing::tracker::edge {
namespace {

constexpr double kNearPlaneM = 1e-3;

// The image's 1st percentile grey level (a 256-bin histogram over [0, 256)).
float BlackLevel(const cv::Mat& gray) {
  std::array<int, 256> hist{};
  for (int y = 0; y < gray.rows; ++y) {
    const float* row = gray.ptr<float>(y);
    for (int x = 0; x < gray.cols; ++x) ++hist[std::clamp(static_cast<int>(row[x]), 0, 255)];
  }
  const double target = 0.01 * static_cast<double>(gray.total());
  double cumulative = 0.0;
  for (int v = 0; v < 256; ++v) {
    cumulative += hist[v];
    if (cumulative >= target) return static_cast<float>(v);
  }
  return 255.0f;
}

// The triangles of the mesh projected at cMo, filled (8-connected: a sub-pixel sliver still
// marks the pixels it crosses); a triangle reaching behind the camera is left out.
cv::Mat ProjectedMask(const cv::Size& size, const core::Camera& camera, const models::TriangleMesh& mesh,
                      const core::SE3& cMo) {
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  std::vector<cv::Point> px(mesh.vertices.size());
  std::vector<char> ok(mesh.vertices.size(), 0);
  constexpr int kShift = 4;  // fillConvexPoly's fixed point: 1/16 px
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const core::Vec3 p_c = cMo * mesh.vertices[i].cast<double>();
    if (p_c.z() < kNearPlaneM) continue;
    const auto p = camera.ProjectPoint(p_c);
    if (!p || !(std::abs(p->x()) < 1e5 && std::abs(p->y()) < 1e5)) continue;
    px[i] = cv::Point(static_cast<int>(p->x() * (1 << kShift)), static_cast<int>(p->y() * (1 << kShift)));
    ok[i] = 1;
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (!ok[t[0]] || !ok[t[1]] || !ok[t[2]]) continue;
    const cv::Point tri[3] = {px[t[0]], px[t[1]], px[t[2]]};
    cv::fillConvexPoly(mask, tri, 3, cv::Scalar(255), cv::LINE_8, kShift);
  }
  return mask;
}

}  // namespace

std::optional<SilhouetteFit> FitSilhouette(const cv::Mat& gray, const core::Camera& camera,
                                           const models::TriangleMesh& mesh_o, const core::SE3& cMo,
                                           double min_contrast, int tolerance_px) {
  const float level = BlackLevel(gray) + static_cast<float>(min_contrast);
  cv::Mat mask = ProjectedMask(gray.size(), camera, mesh_o, cMo);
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
