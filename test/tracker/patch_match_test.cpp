// VO's correlation kernel against its oracle, cv::matchTemplate (TM_CCOEFF_NORMED), on
// textured and low-contrast windows of several shapes; the coarse-to-fine match against
// a known subpixel shift; and the block-wise interest points against the same search
// run on the whole image.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "homing/tracker/vo/features.hpp"
#include "homing/tracker/vo/patch_match.hpp"

namespace homing::tracker::vo {
namespace {

cv::Mat Texture(int rows, int cols, double contrast, double offset) {
  cv::Mat img(rows, cols, CV_32F);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(img, img, cv::Size(7, 7), 1.6);
  img = img * contrast + offset;
  return img;
}

// eq. 11 in double, position by position: the reference where float sums lose digits.
double DirectNcc(const cv::Mat& img, const cv::Mat& templ, int x, int y) {
  const int n = templ.rows;
  double si = 0, st = 0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) si += img.at<float>(y + r, x + c), st += templ.at<float>(r, c);
  si /= n * n, st /= n * n;
  double cross = 0, vi = 0, vt = 0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double a = img.at<float>(y + r, x + c) - si, b = templ.at<float>(r, c) - st;
      cross += a * b, vi += a * a, vt += b * b;
    }
  return cross / std::sqrt(vi * vt);
}

const std::tuple<int, int, int> kShapes[] = {{7, 41, 41}, {15, 17, 17}, {21, 5, 5}, {11, 3, 9}, {5, 13, 1}};

TEST(ZnccScores, EqualsMatchTemplateOnEveryWindowShape) {
  const cv::Mat img = Texture(200, 240, 1.0, 0.0);
  for (auto [n, w, h] : kShapes) {
    const cv::Mat templ = img(cv::Rect(100, 80, n, n)).clone();
    const cv::Rect corners(90, 70, w, h);
    cv::Mat oracle;
    cv::matchTemplate(img(cv::Rect(corners.x, corners.y, w + n - 1, h + n - 1)), templ, oracle, cv::TM_CCOEFF_NORMED);
    const cv::Mat ours = ZnccScores(img, templ, corners);
    ASSERT_EQ(ours.size(), oracle.size());
    EXPECT_LT(cv::norm(ours, oracle, cv::NORM_INF), 2e-5) << "n " << n << " w " << w;
  }
}

// A faint texture on a bright base (2 % contrast about 0.6), where matchTemplate's float
// transforms lose several digits (measured up to 0.9 off): against eq. 11 in double.
TEST(ZnccScores, KeepsItsDigitsOnAFaintTexture) {
  const cv::Mat img = Texture(200, 240, 0.02, 0.6);
  for (auto [n, w, h] : kShapes) {
    const cv::Mat templ = img(cv::Rect(100, 80, n, n)).clone();
    const cv::Mat ours = ZnccScores(img, templ, cv::Rect(90, 70, w, h));
    double worst = 0.0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        worst = std::max(worst, std::abs(ours.at<float>(y, x) - DirectNcc(img, templ, 90 + x, 70 + y)));
    EXPECT_LT(worst, 1e-4) << "n " << n << " w " << w;
  }
}

TEST(ZnccScores, FlatWindowScoresMinusOne) {
  const cv::Mat img(40, 40, CV_32F, cv::Scalar(0.5));
  const cv::Mat templ = Texture(40, 40, 1.0, 0.0)(cv::Rect(0, 0, 7, 7)).clone();
  const cv::Mat s = ZnccScores(img, templ, cv::Rect(2, 2, 5, 5));
  double lo = 0, hi = 0;
  cv::minMaxLoc(s, &lo, &hi);
  EXPECT_EQ(lo, -1.0);
  EXPECT_EQ(hi, -1.0);
}

// The image shifted by a known subpixel amount (a linear-phase warp of a smooth texture):
// the match lands within a tenth of a pixel of it (the biquadratic peak's bias on a
// broad peak, ncc.hpp: 0.03-0.3 px), coarse to fine over a wide window.
TEST(MatchPatch, FindsAKnownSubpixelShiftCoarseToFine) {
  const cv::Mat img = Texture(240, 320, 1.0, 0.0);
  const core::Vec2 shift(9.3, -6.6);
  cv::Mat moved;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, shift.x(), 0, 1, shift.y());
  cv::warpAffine(img, moved, M, img.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  const core::Vec2 at(160, 120);
  for (auto [n, levels] : {std::pair{21, 3}, std::pair{15, 1}}) {
    const cv::Mat templ = img(cv::Rect(int(at.x()) - n / 2, int(at.y()) - n / 2, n, n)).clone();
    const auto m = MatchPatch(BuildPatchPyramid(moved, 3), templ, at, levels == 1 ? 45 : 97, levels);
    ASSERT_TRUE(m.has_value()) << n;
    EXPECT_GT(m->score, 0.95);
    EXPECT_LT((m->center_px - (at + shift)).norm(), 0.1) << n << ": " << m->center_px.transpose();
  }
  // Nothing where the window leaves the image.
  const cv::Mat templ = img(cv::Rect(150, 110, 15, 15)).clone();
  EXPECT_FALSE(MatchPatch(BuildPatchPyramid(moved, 3), templ, core::Vec2(20, 120), 97, 3).has_value());
}

// Searching only the blocks short of points finds, in them, what the whole-image search
// finds: a keyframe's top-up equals a fresh detection restricted to those blocks.
TEST(DetectFeatures, BlocksShortOfPointsGetTheWholeImageSearchsPoints) {
  const cv::Mat img = Texture(480, 640, 1.0, 0.0);
  FeatureParams params;
  const std::vector<core::Vec2> all = DetectFeatures(img, params);
  ASSERT_EQ(all.size(), static_cast<std::size_t>(params.grid_cols * params.grid_rows * params.per_block));
  // The blocks below the first row hold the fresh detection's own points: only the first
  // row's blocks are searched again, and they must come out as before.
  std::vector<core::Vec2> occupied, expected;
  for (const core::Vec2& p : all) (p.y() < 480.0 / params.grid_rows ? expected : occupied).push_back(p);
  const std::vector<core::Vec2> topped = DetectFeatures(img, params, occupied);
  ASSERT_EQ(topped.size(), expected.size());
  for (std::size_t i = 0; i < topped.size(); ++i) EXPECT_LT((topped[i] - expected[i]).norm(), 1e-9) << i;
}

}  // namespace
}  // namespace homing::tracker::vo
