// The rover target tracker's pieces against independent oracles: coarse-to-fine NCC
// against cv::matchTemplate (TM_CCOEFF_NORMED over the full window), the template warp
// against a known similarity, seed 001 eqs. 6-10 against a known camera motion, point
// stereo against the exact disparity of a textured plane, and the flown tracker's loss
// criteria.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "homing/core/camera_conversion.hpp"
#include "homing/core/look_at.hpp"
#include "homing/tracker/target/affine_refiner.hpp"
#include "homing/tracker/target/ncc.hpp"
#include "homing/tracker/target/point_stereo_match.hpp"
#include "homing/tracker/target/template_warp.hpp"
#include "homing/tracker/target/visual_target_tracker.hpp"

namespace homing::tracker::target {
namespace {

using core::kDeg;

// Natural-looking low-contrast texture: blurred noise at two scales.
cv::Mat Texture(int w, int h, int seed) {
  cv::RNG rng(seed);
  cv::Mat a(h, w, CV_32F), b(h, w, CV_32F);
  rng.fill(a, cv::RNG::NORMAL, 0.0, 1.0);
  rng.fill(b, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(a, a, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(b, b, cv::Size(0, 0), 5.0);
  return 0.5f + 0.15f * a + 0.4f * b;
}

cv::Mat Shift(const cv::Mat& image, double dx, double dy) {
  cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy), out;
  cv::warpAffine(image, out, M, image.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return out;
}

TEST(Ncc, FindsTheSamePeakAsOpenCvOverTheFullWindow) {
  const cv::Mat image = Texture(400, 300, 1);
  int same = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int dx = -60 + 6 * trial, dy = 50 - 5 * trial;
    const cv::Mat moved = Shift(image, dx, dy);
    const core::Vec2 c(200, 150);
    cv::Mat templ = image(cv::Rect(190, 140, 21, 21)).clone();
    const auto m = MatchNcc(moved, templ, c, {.search_px = 161});
    ASSERT_TRUE(m) << m.error();
    // Oracle: the exhaustive OpenCV search of the same window.
    cv::Mat window = moved(cv::Rect(200 - 80, 150 - 80, 161, 161)), score;
    cv::matchTemplate(window, templ, score, cv::TM_CCOEFF_NORMED);
    cv::Point best;
    double best_score = 0;
    cv::minMaxLoc(score, nullptr, &best_score, nullptr, &best);
    const core::Vec2 oracle(120 + best.x + 10, 70 + best.y + 10);
    same += (m->integer_px - oracle).norm() < 1e-9;
    EXPECT_NEAR(m->score, best_score, 1e-4);
    EXPECT_LT((m->center_px - core::Vec2(200 + dx, 150 + dy)).norm(), 0.15) << "trial " << trial;
  }
  EXPECT_EQ(same, 20);
}

TEST(Ncc, SubpixelShiftIsRecovered) {
  const cv::Mat image = Texture(300, 300, 2);
  const cv::Mat templ = image(cv::Rect(140, 140, 21, 21)).clone();
  for (double f : {0.25, 0.5, 0.75}) {
    const auto m = MatchNcc(Shift(image, 3 + f, -2 - f), templ, core::Vec2(150, 150), {.search_px = 61});
    ASSERT_TRUE(m);
    // The gradient fit (the default); its bilinear resampling leaves ~0.05 px on fine texture.
    EXPECT_NEAR(m->center_px.x(), 153 + f, 0.06);
    EXPECT_NEAR(m->center_px.y(), 148 - f, 0.06);
  }
}

// The flown tracker's template is magnified (eq. 6) and matched at every step, so a
// subpixel bias adds up over a traverse. On a broad-peaked texture magnified 5 % about
// the target and shifted by fractions of a pixel (an exact warp), the gradient fit lands
// within a few hundredths of a pixel; the biquadratic fit of the 3x3 scores does not.
TEST(Ncc, GradientSubpixelRemovesTheBiquadraticPeakBias) {
  cv::RNG rng(7);
  cv::Mat a(400, 400, CV_32F), b(400, 400, CV_32F);
  rng.fill(a, cv::RNG::NORMAL, 0.0, 1.0);
  rng.fill(b, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(a, a, cv::Size(0, 0), 2.5);
  cv::GaussianBlur(b, b, cv::Size(0, 0), 6.0);
  const cv::Mat image = 0.5f + 0.05f * a + 0.5f * b;  // broad blobs, weak fine detail
  const double scale = 1.05;
  double gradient_err = 0.0, biquadratic_err = 0.0, gradient_max = 0.0;
  int n = 0;
  for (const core::Vec2& c : {core::Vec2(150, 160), core::Vec2(230, 210), core::Vec2(190, 250)}) {
    const cv::Mat templ = WarpTemplate(image, c, scale, 0.0, 21);
    for (double dx : {0.0, 0.2, 0.4, 0.6, 0.8})
      for (double dy : {0.1, 0.45, 0.7}) {
        const core::Vec2 truth = c + core::Vec2(dx, dy);
        // next(x) = image(c + (x - truth) / scale): magnified about c, then shifted.
        cv::Mat M = (cv::Mat_<double>(2, 3) << 1 / scale, 0, c.x() - truth.x() / scale, 0, 1 / scale,
                     c.y() - truth.y() / scale);
        cv::Mat next;
        cv::warpAffine(image, next, M, image.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
        NccParams p{.search_px = 61};
        const auto g = MatchNcc(next, templ, c, p);
        p.subpixel = NccParams::Subpixel::kBiquadratic;
        const auto q = MatchNcc(next, templ, c, p);
        ASSERT_TRUE(g && q);
        EXPECT_TRUE(g->gradient_refined);
        EXPECT_FALSE(q->gradient_refined);
        EXPECT_EQ(g->integer_px, q->integer_px);
        gradient_err += (g->center_px - truth).norm(), biquadratic_err += (q->center_px - truth).norm(), ++n;
        gradient_max = std::max(gradient_max, (g->center_px - truth).norm());
      }
  }
  EXPECT_LT(gradient_err / n, 0.03);
  EXPECT_LT(gradient_max, 0.08);
  EXPECT_LT(gradient_err, 0.5 * biquadratic_err);
}

// Parallax inside the template: the centre's neighbourhood (the designated point's
// surface, radius 6 px) moves 0.3 px, the rim (another depth on a curved rock) 1.5 px.
// The uniform fit follows the rim (it has most of the pixels); a Gaussian window pulls
// the fit toward the centre, the more so the narrower it is.
TEST(Ncc, GaussianWindowedFitFollowsTheCentreWhenTheRimMovesWithParallax) {
  const cv::Mat image = Texture(300, 300, 4);
  const core::Vec2 c(150, 150);
  const cv::Mat templ = image(cv::Rect(140, 140, 21, 21)).clone();
  cv::Mat centre_weight(image.size(), CV_32F);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const double r = std::hypot(x - c.x(), y - c.y());
      centre_weight.at<float>(y, x) = float(1.0 / (1.0 + std::exp(r - 6.0)));  // 1 inside 6 px, 0 at the rim
    }
  const cv::Mat near = Shift(image, 0.3, 0.0), far = Shift(image, 1.5, 0.0);
  const cv::Mat next = near.mul(centre_weight) + far.mul(1.0f - centre_weight);
  auto error_px = [&](double sigma_px) {
    NccParams p{.search_px = 61};
    p.subpixel_sigma_px = sigma_px;
    const auto m = MatchNcc(next, templ, c, p);
    EXPECT_TRUE(m && m->gradient_refined);
    return m ? std::abs(m->center_px.x() - (c.x() + 0.3)) : 1e9;
  };
  const double uniform = error_px(0.0), sigma4 = error_px(4.0), sigma2 = error_px(2.0);
  EXPECT_GT(uniform, 0.8);  // near the rim's 1.2 px
  EXPECT_LT(sigma4, 0.7 * uniform);
  EXPECT_LT(sigma2, 0.2);
  EXPECT_LT(sigma2, 0.25 * uniform);
}

// A 30 % compression across the template (a 45 deg face turned by a 15 deg step) plus a
// subpixel shift: the affine gradient fit still converges, with the centre to 0.1 px.
TEST(Ncc, AffineFitConvergesUnderAThirtyPercentForeshortening) {
  const cv::Mat image = Texture(300, 300, 5);
  const core::Vec2 c(150, 150), truth(150.4, 149.7);
  const cv::Mat templ = image(cv::Rect(140, 140, 21, 21)).clone();
  // next(x) = image(c + D^-1 (x - truth)): compressed 0.7 along x about the target.
  const double sx = 0.7;
  cv::Mat M = (cv::Mat_<double>(2, 3) << 1 / sx, 0, c.x() - truth.x() / sx, 0, 1, c.y() - truth.y()), next;
  cv::warpAffine(image, next, M, image.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
  NccParams p{.search_px = 61};
  p.subpixel = NccParams::Subpixel::kGradientAffine;
  const auto m = MatchNcc(next, templ, c, p);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->gradient_refined);
  EXPECT_LT((m->center_px - truth).norm(), 0.1);
}

TEST(TemplateWarp, ScaledAndRolledTemplateMatchesTheMovedSurface) {
  const cv::Mat image = Texture(400, 400, 3);
  const core::Vec2 c(200, 200);
  const double scale = 1.25, roll = 12 * kDeg;
  // The next image: the surface magnified and rolled (clockwise, y down) about c, shifted.
  cv::Mat M = cv::getRotationMatrix2D(cv::Point2f(200, 200), -roll / kDeg, scale);
  M.at<double>(0, 2) += 7, M.at<double>(1, 2) -= 4;
  cv::Mat next;
  cv::warpAffine(image, next, M, image.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  const cv::Mat warped = WarpTemplate(image, c, scale, roll, 21);
  const cv::Mat plain = WarpTemplate(image, c, 1.0, 0.0, 21);
  const auto a = MatchNcc(next, warped, c, {.search_px = 81});
  const auto b = MatchNcc(next, plain, c, {.search_px = 81});
  ASSERT_TRUE(a && b);
  EXPECT_LT((a->center_px - core::Vec2(207, 196)).norm(), 0.3);
  EXPECT_GT(a->score, 0.97);
  EXPECT_LT(b->score, a->score - 0.1);
}

// Seed 000's affine stage: the original templates, cut at designation, find the target
// after a 2.2x magnification with roll and shear from a seed 3 px off, to a fraction of a
// pixel; a seed it cannot confirm (a blank image) leaves the seed standing.
TEST(AffineRefiner, RecoversAMagnifiedShearedTargetFromTheOriginalTemplates) {
  const cv::Mat image = Texture(400, 400, 5);
  const core::Vec2 c(200, 200);
  const OriginalTemplates originals = CutOriginalTemplates(image, c, {});
  Eigen::Matrix2d A;
  A << 2.2 * std::cos(0.2), -2.0 * std::sin(0.2) + 0.15, 2.2 * std::sin(0.2), 2.0 * std::cos(0.2);
  const core::Vec2 t(310.0, 290.0);  // the target in the next image
  cv::Mat M = (cv::Mat_<double>(2, 3) << A(0, 0), A(0, 1), t.x() - A(0, 0) * c.x() - A(0, 1) * c.y(), A(1, 0), A(1, 1),
               t.y() - A(1, 0) * c.x() - A(1, 1) * c.y());
  cv::Mat next;
  cv::warpAffine(image, next, M, cv::Size(600, 600), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  Eigen::Matrix2d A0;  // the prediction: scale and roll only
  A0 << 2.1 * std::cos(0.2), -2.1 * std::sin(0.2), 2.1 * std::sin(0.2), 2.1 * std::cos(0.2);
  const AffineRefinement r = RefineAffine(next, originals, t + core::Vec2(3.0, -2.0), A0);
  EXPECT_EQ(r.stages_passed, 3);
  EXPECT_LT((r.center_px - t).norm(), 0.15);
  EXPECT_LT((r.A - A).norm(), 0.05);
  EXPECT_GT(r.ncc, 0.95);
  const cv::Mat blank(600, 600, CV_32F, cv::Scalar(0.5));
  const AffineRefinement none = RefineAffine(blank, originals, t, A0);
  EXPECT_EQ(none.stages_passed, 0);
  EXPECT_EQ(none.center_px, t);
}

core::PinholeCamera Navcam() {
  core::PinholeCamera cam;
  cam.width_px = 1024, cam.height_px = 768;
  cam.fx = cam.fy = 0.006 / 4.65e-6;
  cam.cx = 511.5, cam.cy = 383.5;
  return cam;
}

TEST(TemplateWarp, Seed001Equations6To10GiveTheCameraMotionsScaleAndRoll) {
  const core::Vec3 p(5, 0.3, 0.1);
  const core::SE3 sMc_old = core::LookAt(core::Vec3(0, 0, 1.5), p, core::Vec3(0, 0, 1));
  // Closer by 1 m along the line of sight, and rolled 7 deg about the optical axis.
  const core::Vec3 dir = (p - sMc_old.translation()).normalized();
  core::SE3 sMc_new = sMc_old;
  sMc_new = core::SE3(sMc_old.rotation() * core::ExpSO3(core::Vec3(0, 0, 7 * kDeg)), sMc_old.translation() + dir);
  const auto old_cam = core::PinholeToCahvor(Navcam(), sMc_old), new_cam = core::PinholeToCahvor(Navcam(), sMc_new);
  ASSERT_TRUE(old_cam && new_cam);
  // The same motion through the CAHVOR models and through the pinholes themselves, placed.
  const core::PlacedCamera pin_old{Navcam(), sMc_old.Inverse()}, pin_new{Navcam(), sMc_new.Inverse()};
  for (const auto& [a, b] :
       {std::pair{core::PlacedCamera{*old_cam}, core::PlacedCamera{*new_cam}}, std::pair{pin_old, pin_new}}) {
    const auto w = PredictTemplateWarp(a, b, p);
    ASSERT_TRUE(w);
    const double d = (p - sMc_old.translation()).norm();
    EXPECT_NEAR(w->scale, d / (d - 1.0), 1e-12);
    // The camera turned +7 deg about its z (x toward y): the scene turns -7 deg in the image.
    EXPECT_NEAR(w->roll_rad, -7 * kDeg, 1e-3);
  }
}

// Through a lens with strong barrel distortion, a target near the image corner seen again by
// the same camera needs no warp: the old image's own direction of the adjacent point is taken
// off (its absolute direction there is several degrees off the rows).
TEST(TemplateWarp, TheSameDistortedCameraGivesNoRollAtTheCorner) {
  core::PinholeCamera lens;
  lens.width_px = 640, lens.height_px = 480, lens.fx = lens.fy = 536.0, lens.cx = 342.4, lens.cy = 235.5;
  lens.distortion = core::Distortion{-0.265, -0.047, 1.8e-3, -3.2e-4, 0.252};
  const core::PlacedCamera cam{lens};
  const auto ray = cam.Unproject(core::Vec2(40.0, 440.0));
  ASSERT_TRUE(ray);
  const core::Vec3 p = ray->origin + 0.9 * ray->direction;
  const auto w = PredictTemplateWarp(cam, cam, p);
  ASSERT_TRUE(w);
  EXPECT_NEAR(w->scale, 1.0, 1e-12);
  EXPECT_NEAR(w->roll_rad, 0.0, 1e-12);
  const auto a = cam.Project(p), b = cam.Project(p + 0.05 * core::Vec3::UnitX());
  ASSERT_TRUE(a && b);
  EXPECT_GT(std::abs(std::atan2((b->pixel - a->pixel).y(), (b->pixel - a->pixel).x())), 2 * kDeg);
}

// A rectified navcam pair 20 cm apart on a fronto-parallel textured plane at Z = 4 m
// (disparity f B / Z), the right image moved down_px lower than the calibration says.
struct PlanePair {
  core::PinholeCamera cam = Navcam();
  double Z = 4.0, B = 0.2, disparity = cam.fx * B / Z;
  cv::Mat left, right;
  std::optional<core::PlacedCamera> L, R;
};
PlanePair MakePlanePair(double down_px) {
  PlanePair p;
  p.left = Texture(1024, 768, 4), p.right = Shift(p.left, -p.disparity, down_px);
  if (auto l = core::PinholeToCahvor(p.cam, core::SE3())) p.L = core::PlacedCamera{*l};
  if (auto r = core::PinholeToCahvor(p.cam, core::SE3(core::Mat3::Identity(), core::Vec3(p.B, 0, 0))))
    p.R = core::PlacedCamera{*r};
  return p;
}

TEST(PointStereo, MatchesTheExactDisparityOfATexturedPlane) {
  const PlanePair pair = MakePlanePair(0.0);
  const auto& [cam, Z, B, disparity, left, right, L, R] = pair;
  ASSERT_TRUE(L && R);
  for (const core::Vec2& px : {core::Vec2(500, 380), core::Vec2(300.3, 200.7), core::Vec2(700, 600)}) {
    const auto m = MatchPointStereo(left, right, *L, *R, px, {.max_disparity_px = 80});
    ASSERT_TRUE(m) << m.error();
    EXPECT_GT(m->score, 0.95);  // the best curve sample lies up to 0.5 px off (disparity 64.5 px)
    EXPECT_NEAR(m->right_px.x(), px.x() - disparity, 0.1);
    EXPECT_NEAR(m->right_px.y(), px.y(), 0.1);
    const auto t = core::TriangulatePixels(*L, px, *R, m->right_px, 0.2);
    ASSERT_TRUE(t);
    EXPECT_NEAR(t->point.z(), Z, Z * Z / (cam.fx * B) * 0.1);  // eq. 1 at 0.1 px
  }
}

TEST(PointStereo, TheCoarsePassOnTheCurveStillFindsAMatchOffItWithinTheTolerance) {
  // The right image 0.7 px lower than the calibration says (a pair slightly off its
  // calibration): the refinement's rows find it whether the coarse pass searched them or not.
  const PlanePair pair = MakePlanePair(0.7);
  const auto& [cam, Z, B, disparity, left, right, L, R] = pair;
  ASSERT_TRUE(L && R);
  for (bool on_curve : {false, true}) {
    const PointStereoMatchParams params{
        .vertical_tolerance_px = 1, .max_disparity_px = 80, .refine_candidates = 1, .coarse_on_curve = on_curve};
    for (const core::Vec2& px : {core::Vec2(500, 380), core::Vec2(300.3, 200.7), core::Vec2(700, 600)}) {
      const auto m = MatchPointStereo(left, right, *L, *R, px, params);
      ASSERT_TRUE(m) << m.error();
      EXPECT_NEAR(m->right_px.x(), px.x() - disparity, 0.15) << on_curve;
      EXPECT_NEAR(m->right_px.y(), px.y() + 1.0, 1e-9) << on_curve;  // the row nearest the shift
    }
  }
}

// A confident match of the wrong place: the designated patch is hidden from the right camera
// and a copy of it (a repeated texture) sits 48 px to its left, so the forward search finds
// the copy's right view at a high score. Searched back from there, the right template lands
// on the copy, not on the designated pixel: the forward-backward check refuses it.
TEST(PointStereo, TheForwardBackwardCheckRefusesARepeatedPatternsMatch) {
  PlanePair pair = MakePlanePair(0.0);
  ASSERT_TRUE(pair.L && pair.R);
  const core::Vec2 px(500, 380);
  const int n = 41, x0 = int(px.x()) - n / 2, y0 = int(px.y()) - n / 2;
  cv::Mat noise(n, n, CV_32F);
  cv::randn(noise, 0.0, 0.003);  // a tenth of the texture's contrast
  cv::Mat copy = pair.left(cv::Rect(x0, y0, n, n)) + noise;
  copy.copyTo(pair.left(cv::Rect(x0 - 48, y0, n, n)));
  pair.right = Shift(pair.left, -pair.disparity, 0.0);
  Texture(n, n, 9).copyTo(pair.right(cv::Rect(int(x0 - pair.disparity), y0, n, n)));  // hidden from the right
  const StereoStop stop{pair.left, pair.right, *pair.L, *pair.R};
  VisualTargetTrackerParams params;
  const auto refused = VisualTargetTracker::Designate(stop, px, params);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().find("forward-backward"), std::string::npos) << refused.error();
  params.max_back_match_px = 0.0;  // without the check the copy is designated, 48 px of disparity off
  const auto wrong = VisualTargetTracker::Designate(stop, px, params);
  ASSERT_TRUE(wrong) << wrong.error();
  EXPECT_GT(std::abs(wrong->target_s().z() - pair.Z), 0.5);
}

}  // namespace
}  // namespace homing::tracker::target
