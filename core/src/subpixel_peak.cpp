#include "homing/core/subpixel_peak.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>
#include <cmath>

namespace homing::core {

std::expected<double, std::string> ParabolaPeakOffset(double y_minus, double y0, double y_plus) {
  const double curvature = y_minus - 2.0 * y0 + y_plus;
  if (!(curvature < 0.0) || y0 < y_minus || y0 < y_plus) {
    return std::unexpected(fmt::format("centre {} is not a strict maximum of ({}, {}, {})", y0, y_minus, y0, y_plus));
  }
  return 0.5 * (y_minus - y_plus) / curvature;
}

std::expected<SubpixelPeak, std::string> BiquadraticPeak(const Mat3& n) {
  // Design matrix of the 9 samples at x, y in {-1, 0, 1}; solved once in closed form
  // via the normal equations (the 6x6 system is tiny and well conditioned).
  Eigen::Matrix<double, 9, 6> A;
  Eigen::Matrix<double, 9, 1> b;
  int k = 0;
  for (int y = -1; y <= 1; ++y) {
    for (int x = -1; x <= 1; ++x, ++k) {
      A.row(k) << 1.0, x, y, x * x, x * y, y * y;
      b[k] = n(y + 1, x + 1);
    }
  }
  const Eigen::Matrix<double, 6, 1> c = (A.transpose() * A).ldlt().solve(A.transpose() * b);
  Mat2 Hs;
  Hs << 2.0 * c[3], c[4], c[4], 2.0 * c[5];
  if (!(Hs(0, 0) < 0.0 && Hs.determinant() > 0.0)) return std::unexpected(std::string("fit has no maximum"));
  const Vec2 offset = -Hs.inverse() * Vec2(c[1], c[2]);
  if (!(std::abs(offset.x()) < 1.0 && std::abs(offset.y()) < 1.0)) {
    return std::unexpected(
        fmt::format("maximum ({:.3f}, {:.3f}) is outside the 3x3 neighbourhood", offset.x(), offset.y()));
  }
  const double x = offset.x(), y = offset.y();
  return SubpixelPeak{offset, c[0] + c[1] * x + c[2] * y + c[3] * x * x + c[4] * x * y + c[5] * y * y};
}

ImagePeak FindSubpixelMaximum(const cv::Mat& response) {
  CV_Assert(response.channels() == 1 && !response.empty());
  cv::Mat r;
  response.convertTo(r, CV_64F);
  double max_value = 0.0;
  cv::Point max_loc;
  cv::minMaxLoc(r, nullptr, &max_value, nullptr, &max_loc);
  ImagePeak out{Vec2(max_loc.x, max_loc.y), max_value, false};
  if (max_loc.x < 1 || max_loc.y < 1 || max_loc.x >= r.cols - 1 || max_loc.y >= r.rows - 1) return out;
  Mat3 n;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) n(y, x) = r.at<double>(max_loc.y - 1 + y, max_loc.x - 1 + x);
  }
  if (const auto peak = BiquadraticPeak(n)) {
    out.location += peak->offset;
    out.refined = true;
  }
  return out;
}

}  // namespace homing::core
