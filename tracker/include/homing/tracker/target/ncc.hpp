#pragma once
// Normalized cross-correlation template matching (seed 001 eq. 11), coarse to fine (its
// section 4.3.2): an exhaustive search of the window at the coarsest pyramid level, the
// best few local peaks refined level by level in a small neighbourhood, the winner's
// score taken at full resolution and its location refined to subpixel. Images are
// single-channel CV_32F; the template is square with an odd side.
//
// Subpixel: the biquadratic fit of the 3x3 scores is biased on the broad, flat peaks of
// low-contrast natural texture (0.03-0.3 px on the rendered rock, measured against an
// exact synthetic warp), and the flown tracker replaces its template at every update,
// so that bias adds up over a traverse. kGradient continues from it with a Gauss-Newton
// translation (and brightness gain and offset) fit of the template on core's IRLS,
// which has no such bias; kGradientAffine fits an affine distortion of the template as
// well (what the similarity warp of eqs. 6-10 leaves when the view of a rock face turns
// or steepens: foreshortening). Both fall back to the biquadratic point when the fit
// moves more than a pixel or fails.
#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"

namespace homing::tracker::target {

struct NccParams {
  int search_px = 161;  // side of the square search window (seed 001: 161x161)
  int levels = 3;       // pyramid levels (1: exhaustive at full resolution)
  int candidates = 4;   // coarse peaks carried to the next level
  int refine_px = 2;    // +- neighbourhood searched at each finer level
  enum class Subpixel { kBiquadratic, kGradient, kGradientAffine } subpixel = Subpixel::kGradient;
  // The gradient fit's residuals weighted by a Gaussian of this sigma about the template
  // centre (0: uniform). On a curved surface the pixels far from the centre lie at other
  // depths and move with parallax as the view turns; weighting them down keeps the fit on
  // the designated point's own neighbourhood.
  double subpixel_sigma_px = 0.0;  // in [0, kMaxSubpixelSigmaPx]
};
inline constexpr double kMaxSubpixelSigmaPx = 1000.0;

std::expected<NccParams::Subpixel, std::string> ParseSubpixel(const std::string& name);
std::string_view ToString(NccParams::Subpixel subpixel);

struct NccMatch {
  core::Vec2 center_px = core::Vec2::Zero();   // the template centre's best match, subpixel
  core::Vec2 integer_px = core::Vec2::Zero();  // the same at the integer maximum
  double score = -1.0;                         // eq. 11 at the integer peak, full resolution
  bool gradient_refined = false;               // kGradient's fit was used
};

// eq. 11 for the template placed with its top-left corner at (x, y) in image.
double NccAt(const cv::Mat& image, const cv::Mat& templ, int x, int y);

// Best match of `templ` centred within the search window centred at predicted_px.
// Fails when the window leaves too little image to place the template.
std::expected<NccMatch, std::string> MatchNcc(const cv::Mat& image, const cv::Mat& templ,
                                              const core::Vec2& predicted_px, const NccParams& params = {});

// The pyramids a coarse-to-fine match runs on: level l halves the image and the template
// l times (the template's side kept odd; the levels stop before it would fall under 5 px).
void BuildMatchPyramids(const cv::Mat& image, const cv::Mat& templ, int levels, std::vector<cv::Mat>& image_levels,
                        std::vector<cv::Mat>& templ_levels);

// The template of `size` px (odd) centred at center_px, resampled with bilinear
// interpolation so that it shows the surface magnified by `scale` and rolled by
// roll_rad (clockwise in the image, y down) about its centre: how it will look in the
// next image (seed 001 section 4.3.1). Empty if the sampled area leaves the image.
cv::Mat WarpTemplate(const cv::Mat& image, const core::Vec2& center_px, double scale, double roll_rad, int size);

}  // namespace homing::tracker::target
