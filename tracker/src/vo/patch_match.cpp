#include "homing/tracker/vo/patch_match.hpp"

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "homing/core/subpixel_peak.hpp"
#include "homing/tracker/target/ncc.hpp"

namespace homing::tracker::vo {
namespace {

// The best template corner in image's [x0, x1] x [y0, y1] (clamped), with its score.
// scores: the searched corners' scores, scores_origin: the corner of its (0, 0).
std::optional<std::pair<cv::Point, double>> BestIn(const cv::Mat& image, const cv::Mat& templ, int x0, int y0, int x1,
                                                   int y1, cv::Mat& scores, cv::Point& scores_origin) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, image.cols - templ.cols), y1 = std::min(y1, image.rows - templ.rows);
  if (x1 < x0 || y1 < y0) return std::nullopt;
  const cv::Rect area(x0, y0, x1 - x0 + templ.cols, y1 - y0 + templ.rows);
  cv::matchTemplate(image(area), templ, scores, cv::TM_CCOEFF_NORMED);
  scores_origin = cv::Point(x0, y0);
  double best = 0.0;
  cv::Point at;
  cv::minMaxLoc(scores, nullptr, &best, nullptr, &at);
  if (!std::isfinite(best)) return std::nullopt;
  return std::pair{cv::Point(at.x + x0, at.y + y0), best};
}

}  // namespace

std::optional<PatchMatch> MatchPatch(const cv::Mat& image, const cv::Mat& templ, const core::Vec2& predicted_px,
                                     int search_px, int levels) {
  const int n = templ.rows;
  const int reach = search_px / 2 + 3;
  const cv::Rect roi(int(std::floor(predicted_px.x())) - reach, int(std::floor(predicted_px.y())) - reach,
                     2 * reach + 1, 2 * reach + 1);
  if (roi.x < 0 || roi.y < 0 || roi.x + roi.width > image.cols || roi.y + roi.height > image.rows) return std::nullopt;
  std::vector<cv::Mat> I, T;
  target::BuildMatchPyramids(image(roi), templ, levels, I, T);
  const int top = static_cast<int>(I.size()) - 1;
  const double scale = std::ldexp(1.0, -top);
  // The window's corners at the top level: the predicted centre +- half the free travel.
  const core::Vec2 c = (predicted_px - core::Vec2(roi.x, roi.y)) * scale;
  const double travel = 0.5 * (search_px - n) * scale, half_top = 0.5 * (T[top].rows - 1);
  cv::Mat scores;
  cv::Point scores_origin;
  auto best = BestIn(I[top], T[top], int(std::ceil(c.x() - half_top - travel)),
                     int(std::ceil(c.y() - half_top - travel)), int(std::floor(c.x() - half_top + travel)),
                     int(std::floor(c.y() - half_top + travel)), scores, scores_origin);
  for (int l = top - 1; l >= 0 && best; --l) {
    const double h_above = 0.5 * (T[l + 1].rows - 1), h = 0.5 * (T[l].rows - 1);
    const int x = int(std::lround(2.0 * (best->first.x + h_above) - h)),
              y = int(std::lround(2.0 * (best->first.y + h_above) - h));
    best = BestIn(I[l], T[l], x - 2, y - 2, x + 2, y + 2, scores, scores_origin);
  }
  if (!best) return std::nullopt;
  // The 3x3 scores about the full-resolution peak: from the last search's scores where the
  // peak is inside them, else scored again.
  const cv::Point at = best->first;
  PatchMatch m{core::Vec2(roi.x + at.x + 0.5 * (n - 1), roi.y + at.y + 0.5 * (n - 1)), best->second};
  const cv::Point in = at - scores_origin;
  cv::Mat nb;
  cv::Point nb_origin;
  if (in.x >= 1 && in.y >= 1 && in.x + 1 < scores.cols && in.y + 1 < scores.rows) {
    nb = scores(cv::Rect(in.x - 1, in.y - 1, 3, 3));
  } else if (!BestIn(I[0], templ, at.x - 1, at.y - 1, at.x + 1, at.y + 1, nb, nb_origin) ||
             nb_origin != at - cv::Point(1, 1)) {
    nb.release();  // at the image's edge: no 3x3 about the peak
  }
  if (nb.rows == 3 && nb.cols == 3) {
    core::Mat3 s;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) s(r, k) = nb.at<float>(r, k);
    if (auto p = core::BiquadraticPeak(s); p) m.center_px += p->offset;
  }
  return m;
}

}  // namespace homing::tracker::vo
