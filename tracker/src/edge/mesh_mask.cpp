#include "homing/tracker/edge/mesh_mask.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace homing::tracker::edge {
namespace {

// Whether every pixel a small triangle could set is set already (the pixels about its
// vertices' box, fixed point `shift`): a dense mesh's triangles mostly fall inside what
// others filled, and reading a few pixels is far cheaper than filling them. A large
// triangle is filled without the test.
bool AlreadyFilled(const cv::Mat& mask, const cv::Point (&tri)[3], int shift) {
  constexpr int kMaxTestedPixels = 64;
  const int x0 = std::max(0, (std::min({tri[0].x, tri[1].x, tri[2].x}) >> shift) - 1);
  const int x1 = std::min(mask.cols - 1, (std::max({tri[0].x, tri[1].x, tri[2].x}) >> shift) + 1);
  const int y0 = std::max(0, (std::min({tri[0].y, tri[1].y, tri[2].y}) >> shift) - 1);
  const int y1 = std::min(mask.rows - 1, (std::max({tri[0].y, tri[1].y, tri[2].y}) >> shift) + 1);
  if (x0 > x1 || y0 > y1) return true;  // off the image: nothing to set
  if ((x1 - x0 + 1) * (y1 - y0 + 1) > kMaxTestedPixels) return false;
  for (int y = y0; y <= y1; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x)
      if (row[x] == 0) return false;
  }
  return true;
}

}  // namespace

cv::Mat ProjectMeshMask(const cv::Size& size, const core::Camera& camera, const models::TriangleMesh& mesh,
                        const core::SE3& cMo) {
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  std::vector<cv::Point> px(mesh.vertices.size());
  std::vector<char> ok(mesh.vertices.size(), 0);
  constexpr int kShift = 4;  // fillConvexPoly's fixed point: 1/16 px
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const core::Vec3 p_c = cMo * mesh.vertices[i].cast<double>();
    if (p_c.z() < 1e-3) continue;  // at the camera plane: no projection
    const auto p = camera.ProjectPoint(p_c);
    if (!p || !(std::abs(p->x()) < 1e5 && std::abs(p->y()) < 1e5)) continue;
    px[i] = cv::Point(static_cast<int>(p->x() * (1 << kShift)), static_cast<int>(p->y() * (1 << kShift)));
    ok[i] = 1;
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (!ok[t[0]] || !ok[t[1]] || !ok[t[2]]) continue;
    const cv::Point tri[3] = {px[t[0]], px[t[1]], px[t[2]]};
    if (AlreadyFilled(mask, tri, kShift)) continue;
    cv::fillConvexPoly(mask, tri, 3, cv::Scalar(255), cv::LINE_8, kShift);
  }
  return mask;
}

namespace {

// The grey level below which `fraction` of the histogram's pixels lie.
int Percentile(const std::array<int, 256>& hist, double count, double fraction) {
  double cumulative = 0.0;
  for (int v = 0; v < 256; ++v) {
    cumulative += hist[v];
    if (cumulative >= fraction * count && cumulative > 0.0) return v;
  }
  return 255;
}

}  // namespace

BackgroundLevels MeasureBackground(const cv::Mat& gray, const cv::Mat& exclude) {
  std::array<int, 256> hist{};
  int count = 0;
  for (int y = 0; y < gray.rows; ++y) {
    const float* row = gray.ptr<float>(y);
    const std::uint8_t* skip = exclude.empty() ? nullptr : exclude.ptr<std::uint8_t>(y);
    for (int x = 0; x < gray.cols; ++x) {
      if (skip != nullptr && skip[x] != 0) continue;
      ++hist[std::clamp(static_cast<int>(row[x]), 0, 255)];
      ++count;
    }
  }
  BackgroundLevels levels;
  levels.pixels = count;
  if (count == 0) return levels;
  const int median = Percentile(hist, count, 0.5);
  std::array<int, 256> deviation{};
  for (int v = 0; v < 256; ++v) deviation[std::abs(v - median)] += hist[v];
  levels.black = static_cast<float>(Percentile(hist, count, 0.01));
  levels.median = static_cast<float>(median);
  levels.noise = static_cast<float>(1.4826 * Percentile(deviation, count, 0.5));
  return levels;
}

}  // namespace homing::tracker::edge
