#include "homing/tracker/edge/oriented_chamfer.hpp"

#include "homing/tracker/edge/truncated_distance.hpp"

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

OrientedChamfer::OrientedChamfer(const cv::Mat& gray, const ChamferParams& params) : params_(params) { Rebuild(gray); }

void OrientedChamfer::Stretch(const cv::Mat& gray) {
  // Stretched so that the brightest 0.5 % of the lit pixels (those above the darkest level
  // stretched) saturate: the edge thresholds then hold in low light as in good (a dim
  // target's contrasts scale with its brightness). Of the lit pixels, not of the frame: a
  // far target covers less than 0.5 % of it, and would saturate whole, its inner edges gone.
  Buffers& b = buffers_;
  gray.convertTo(b.g32, CV_32F);
  const int channels[] = {0}, bins[] = {256};
  const float range[] = {0.0f, 256.0f};
  const float* ranges[] = {range};
  cv::calcHist(&b.g32, 1, channels, cv::Mat(), b.hist, 1, bins, ranges);
  double lit = 0.0;
  for (int v = kMinBrightLevel; v < 256; ++v) lit += b.hist.at<float>(v);
  double cumulative = 0.0, bright = kMinBrightLevel;
  for (int v = 255; v >= kMinBrightLevel; --v) {
    cumulative += b.hist.at<float>(v);
    if (lit > 0.0 && cumulative >= kBrightFraction * lit) {
      bright = v;
      break;
    }
  }
  b.g32.convertTo(b.g8, CV_8U, 255.0 / bright);
}

void OrientedChamfer::Rebuild(const cv::Mat& gray) {
  Stretch(gray);
  Buffers& b = buffers_;
  cv::GaussianBlur(b.g8, b.blurred, cv::Size(3, 3), 0.0);
  cv::Canny(b.blurred, b.edges, params_.canny_low, params_.canny_high, 3, true);
  cv::Sobel(b.blurred, b.gx, CV_32F, 1, 0, 3);
  cv::Sobel(b.blurred, b.gy, CV_32F, 0, 1, 3);
  // Per bin, 0 where an edge of that bin or a neighbouring one lies (the distance
  // transform measures the distance to the nearest zero).
  for (auto& f : b.free) f.create(b.g8.size(), CV_8U), f.setTo(255);
  for (int y = 0; y < b.edges.rows; ++y) {
    const auto* e = b.edges.ptr<std::uint8_t>(y);
    const auto* px = b.gx.ptr<float>(y);
    const auto* py = b.gy.ptr<float>(y);
    for (int x = 0; x < b.edges.cols; ++x) {
      if (e[x] == 0) continue;
      const int bin = BinOf(px[x], py[x]);
      for (int d = -1; d <= 1; ++d) b.free[(bin + d + kBins) % kBins].at<std::uint8_t>(y, x) = 0;
    }
  }
  cv::findNonZero(b.edges, b.on);
  const std::size_t every = std::max<std::size_t>(1, b.on.size() / std::max(1, params_.max_edge_points));
  edge_points_ = {};
  for (std::size_t i = 0; i < b.on.size(); i += every) {
    edge_points_.pixel.emplace_back(float(b.on[i].x), float(b.on[i].y));
    edge_points_.bin.push_back(BinOf(b.gx.at<float>(b.on[i]), b.gy.at<float>(b.on[i])));
  }
  // Scores read min(truncation, distance): the transform exact up to the truncation suffices.
  const int radius = static_cast<int>(std::ceil(params_.truncation_px));
  for (int bin = 0; bin < kBins; ++bin) TruncatedDistance(b.free[bin], radius, distance_[bin], b.column);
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
