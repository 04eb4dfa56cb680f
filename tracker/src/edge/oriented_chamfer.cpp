#include "homing/tracker/edge/oriented_chamfer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

namespace homing::tracker::edge {
namespace {

constexpr double kBrightFraction = 0.005;
constexpr int kMinBrightLevel = 16;  // a darker image is not stretched further (noise)

int BinOf(double gx, double gy) {
  double a = std::atan2(gy, gx);  // the edge's normal; its sign does not matter
  if (a < 0) a += std::numbers::pi;
  const int b = static_cast<int>(a / std::numbers::pi * OrientedChamfer::kBins);
  return std::clamp(b, 0, OrientedChamfer::kBins - 1);
}

}  // namespace

OrientedChamfer::OrientedChamfer(const cv::Mat& gray, const ChamferParams& params) : params_(params) {
  // Stretched so that the brightest 0.5 % of the pixels saturate: the edge thresholds then
  // hold in low light as in good (a dim target's contrasts scale with its brightness).
  cv::Mat g32, g8;
  gray.convertTo(g32, CV_32F);
  cv::Mat hist;
  const int channels[] = {0}, bins[] = {256};
  const float range[] = {0.0f, 256.0f};
  const float* ranges[] = {range};
  cv::calcHist(&g32, 1, channels, cv::Mat(), hist, 1, bins, ranges);
  double cumulative = 0.0, bright = 255.0;
  for (int v = 255; v >= 0; --v) {
    cumulative += hist.at<float>(v);
    if (cumulative >= kBrightFraction * static_cast<double>(g32.total())) {
      bright = std::max(v, kMinBrightLevel);
      break;
    }
  }
  g32.convertTo(g8, CV_8U, 255.0 / bright);
  cv::Mat blurred, edges, gx, gy;
  cv::GaussianBlur(g8, blurred, cv::Size(3, 3), 0.0);
  cv::Canny(blurred, edges, params.canny_low, params.canny_high, 3, true);
  cv::Sobel(blurred, gx, CV_32F, 1, 0, 3);
  cv::Sobel(blurred, gy, CV_32F, 0, 1, 3);
  // Per bin, 0 where an edge of that bin or a neighbouring one lies (distanceTransform
  // measures the distance to the nearest zero).
  std::array<cv::Mat, kBins> free;
  for (auto& f : free) f = cv::Mat(g8.size(), CV_8U, cv::Scalar(255));
  for (int y = 0; y < edges.rows; ++y) {
    const auto* e = edges.ptr<std::uint8_t>(y);
    const auto* px = gx.ptr<float>(y);
    const auto* py = gy.ptr<float>(y);
    for (int x = 0; x < edges.cols; ++x) {
      if (e[x] == 0) continue;
      const int b = BinOf(px[x], py[x]);
      for (int d = -1; d <= 1; ++d) free[(b + d + kBins) % kBins].at<std::uint8_t>(y, x) = 0;
    }
  }
  std::vector<cv::Point> on;
  cv::findNonZero(edges, on);
  const std::size_t every = std::max<std::size_t>(1, on.size() / std::max(1, params.max_edge_points));
  for (std::size_t i = 0; i < on.size(); i += every) {
    edge_points_.pixel.emplace_back(float(on[i].x), float(on[i].y));
    edge_points_.bin.push_back(BinOf(gx.at<float>(on[i]), gy.at<float>(on[i])));
  }
  for (int b = 0; b < kBins; ++b) cv::distanceTransform(free[b], distance_[b], cv::DIST_L2, cv::DIST_MASK_PRECISE);
}

float OrientedChamfer::Distance(float px, float py, int bin) const {
  const float tau = static_cast<float>(params_.truncation_px);
  const cv::Mat& d = distance_[bin];
  // Outside the image (or not a number): the truncation; checked before the conversion.
  if (!(px >= -0.5f && py >= -0.5f && px < float(d.cols) - 0.5f && py < float(d.rows) - 0.5f)) return tau;
  const int x = static_cast<int>(px + 0.5f), y = static_cast<int>(py + 0.5f);
  return std::min(tau, d.ptr<float>(y)[x]);
}

OrientedChamfer::Prepared OrientedChamfer::Prepare(const std::vector<EdgeSite>& sites) {
  Prepared p;
  p.pixel.reserve(sites.size());
  p.bin.reserve(sites.size());
  for (const EdgeSite& s : sites) {
    p.pixel.push_back(s.pixel.cast<float>());
    p.bin.push_back(BinOf(s.normal.x(), s.normal.y()));
  }
  return p;
}

double OrientedChamfer::Score(const Prepared& sites, const core::Vec2& shift) const {
  if (sites.pixel.empty()) return params_.truncation_px;
  const float sx = static_cast<float>(shift.x()), sy = static_cast<float>(shift.y());
  double sum = 0.0;
  for (std::size_t i = 0; i < sites.pixel.size(); ++i)
    sum += Distance(sites.pixel[i].x() + sx, sites.pixel[i].y() + sy, sites.bin[i]);
  return sum / static_cast<double>(sites.pixel.size());
}

double OrientedChamfer::ReverseScore(const Prepared& sites, const core::Vec2& shift) const {
  const float tau = static_cast<float>(params_.truncation_px);
  if (edge_points_.pixel.empty()) return 0.0;
  const Eigen::Vector2f s = shift.cast<float>();
  double sum = 0.0;
  for (std::size_t i = 0; i < edge_points_.pixel.size(); ++i) {
    float best = tau * tau;
    for (std::size_t j = 0; j < sites.pixel.size(); ++j) {
      const int db = std::abs(sites.bin[j] - edge_points_.bin[i]);
      if (db > 1 && db < kBins - 1) continue;  // another orientation
      best = std::min(best, (sites.pixel[j] + s - edge_points_.pixel[i]).squaredNorm());
    }
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(edge_points_.pixel.size());
}

double OrientedChamfer::Coverage(const std::vector<EdgeSite>& sites, double tolerance_px) const {
  if (sites.empty()) return 0.0;
  int near = 0;
  const Prepared p = Prepare(sites);
  for (std::size_t i = 0; i < p.pixel.size(); ++i)
    near += Distance(p.pixel[i].x(), p.pixel[i].y(), p.bin[i]) <= tolerance_px ? 1 : 0;
  return static_cast<double>(near) / static_cast<double>(sites.size());
}

}  // namespace homing::tracker::edge
