#pragma once
// Subpixel refinement of a discrete maximum (a correlation peak, an edge response).
#include <expected>
#include <string>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"

namespace homing::core {

// Vertex of the parabola through (-1, y_minus), (0, y0), (1, y_plus): offset in
// (-1, 1) from the centre sample. Fails if the centre is not a strict local maximum
// (the parabola does not open downwards).
std::expected<double, std::string> ParabolaPeakOffset(double y_minus, double y0, double y_plus);

struct SubpixelPeak {
  Vec2 offset;       // from the centre of the 3x3 neighbourhood, each in (-1, 1)
  double value = 0;  // fitted surface value at the peak
};
// Least-squares biquadratic f = a + bx + cy + dx^2 + exy + fy^2 on a 3x3 neighbourhood
// (row-major, centre at (1,1)), maximised. Fails if the fit has no maximum (not
// negative definite) or the maximum lies outside the neighbourhood.
std::expected<SubpixelPeak, std::string> BiquadraticPeak(const Mat3& neighbourhood);

// Integer maximum of a single-channel float/double image refined with BiquadraticPeak
// (falls back to the integer location at the border or for a flat peak).
struct ImagePeak {
  Vec2 location;         // x (column), y (row), subpixel
  double value = 0.0;    // the discrete maximum
  bool refined = false;  // whether the biquadratic refinement was applied
};
ImagePeak FindSubpixelMaximum(const cv::Mat& response);

}  // namespace homing::core
