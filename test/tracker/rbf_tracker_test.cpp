// Seed 003's neural-network tracker: the appendix's worked examples of the three feature
// extractors, the prefix-sum extraction against the definition, the RBF network's
// influence fields against hand-worked distances, and the tracker on synthetic frames
// whose target moves by known amounts, leaves, comes back and grows.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "homing/tracker/target/profile_features.hpp"
#include "homing/tracker/target/rbf_network.hpp"
#include "homing/tracker/target/rbf_tracker.hpp"
#include "homing/tracker/target/two_feature_range.hpp"

namespace homing::tracker::target {
namespace {

void ExpectValues(const std::vector<float>& got, const std::vector<double>& want, double tol) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << i;
}

// The appendix: the region 1..9 row by row.
TEST(ProfileFeatures, ReproduceTheAppendixExamples) {
  const cv::Mat region = (cv::Mat_<unsigned char>(3, 3) << 1, 2, 3, 4, 5, 6, 7, 8, 9);
  ExpectValues(ExtractProfile(region, ProfileExtractor::kHV), {6, 15, 24, 12, 15, 18}, 1e-6);
  // 1, 2.5, 4 | 2, 2.5, 3 stretched over min 1, range 3 (the appendix rounds to 33.3, 66.7).
  ExpectValues(ExtractProfile(region, ProfileExtractor::kHVMean), {0, 50, 100, 100.0 / 3, 50, 200.0 / 3}, 1e-4);
  // 0 + 50 - 100 - 33.3 = -83.3; 50 + 100 - 33.3 - 50 = 66.7; 100 + 33.3 - 50 - 66.7 = 16.7.
  ExpectValues(ExtractProfile(region, ProfileExtractor::kHVMeanGradient), {-250.0 / 3, 200.0 / 3, 50.0 / 3}, 1e-4);
  EXPECT_EQ(FeatureLength(ProfileExtractor::kHVMeanGradient, 10, 8), 15);
  EXPECT_EQ(FeatureLength(ProfileExtractor::kHV, 10, 8), 18);  // the seed's 10 x 8 region: 18 dimensions
  // A flat square region: every sum equal, nothing to stretch (zeros). A flat 5 x 4 one is
  // not flat to HVMean: its rows sum to 36 and its columns to 45 (0 and 100 after the stretch).
  ExpectValues(ExtractProfile(cv::Mat(4, 4, CV_8U, cv::Scalar(9)), ProfileExtractor::kHVMean),
               std::vector<double>(8, 0.0), 0.0);
  ExpectValues(ExtractProfile(cv::Mat(5, 4, CV_8U, cv::Scalar(9)), ProfileExtractor::kHVMean),
               {0, 0, 0, 0, 0, 100, 100, 100, 100}, 1e-4);
  EXPECT_TRUE(ParseProfileExtractor("HVMeanGradient").has_value());
  EXPECT_FALSE(ParseProfileExtractor("hv").has_value());
}

cv::Mat Terrain(int rows, int cols, int seed) {
  cv::Mat noise(rows, cols, CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  cv::Mat out;
  cv::normalize(noise, noise, 60, 140, cv::NORM_MINMAX);
  noise.convertTo(out, CV_8U);
  return out;
}

TEST(ProfileImage, EqualsTheDefinitionAnywhere) {
  const cv::Mat img = Terrain(120, 160, 3);
  const ProfileImage p(img);
  for (ProfileExtractor e : {ProfileExtractor::kHV, ProfileExtractor::kHVMean, ProfileExtractor::kHVMeanGradient})
    for (auto [x, y, w, h] : {std::tuple{0, 0, 16, 16}, std::tuple{37, 51, 10, 8}, std::tuple{144, 104, 16, 16}}) {
      const std::vector<float> want = ExtractProfile(img(cv::Rect(x, y, w, h)), e);
      std::vector<float> got(w + h);
      p.Extract(e, x, y, w, h, got.data());
      got.resize(want.size());
      for (std::size_t i = 0; i < want.size(); ++i)
        EXPECT_NEAR(got[i], want[i], 1e-3 * (1.0 + std::abs(want[i]))) << ToString(e) << " " << i;
    }
}

// Influence fields by hand, in a 2-D feature space (L1 distances).
TEST(RbfNetwork, FieldsShrinkToTheNearestCounterExample) {
  RbfNetwork net;
  EXPECT_TRUE(net.Learn({0, 0}, 1));
  EXPECT_TRUE(std::isinf(net.neurons()[0].influence));  // nothing to stop it yet
  net.CounterExample({3, 0});
  EXPECT_FLOAT_EQ(net.neurons()[0].influence, 3.0f);
  const float inside[] = {2, 0.5f}, edge[] = {3, 0}, diagonal[] = {1.5f, 1.6f};
  EXPECT_EQ(net.Respond(inside, 1).firing, 1);
  EXPECT_FLOAT_EQ(net.Respond(inside, 1).best_ratio, 2.5f / 3.0f);
  EXPECT_EQ(net.Respond(edge, 1).firing, 0);
  EXPECT_EQ(net.Respond(diagonal, 1).firing, 0);  // L1 3.1 > 3
  // Another category: its field stops at the counter-example seen (7) before the other
  // class's neuron (10); the first neuron keeps its 3.
  EXPECT_TRUE(net.Learn({10, 0}, 2));
  EXPECT_FLOAT_EQ(net.neurons()[1].influence, 7.0f);
  EXPECT_FLOAT_EQ(net.neurons()[0].influence, 3.0f);
  // A vector its own category already covers commits nothing; one outside does, and
  // shrinks the other category's neuron it lies in (2 from it).
  EXPECT_FALSE(net.Learn({1, 0}, 1));
  EXPECT_TRUE(net.Learn({8, 0}, 1));
  EXPECT_FLOAT_EQ(net.neurons()[1].influence, 2.0f);
  EXPECT_EQ(net.Count(1), 2);
  EXPECT_EQ(net.Count(2), 1);
}

// A textured rock on textured ground: the frame is the ground with the rock pasted at a
// known place (and scale).
cv::Mat Frame(const cv::Mat& ground, const cv::Mat& rock, const core::Vec2& centre_px, double scale = 1.0) {
  cv::Mat out = ground.clone(), mask(rock.size(), CV_8U, cv::Scalar(0));
  cv::ellipse(mask, cv::Point(rock.cols / 2, rock.rows / 2), cv::Size(rock.cols / 2 - 1, rock.rows / 2 - 1), 0, 0, 360,
              cv::Scalar(255), -1);
  const cv::Mat M = (cv::Mat_<double>(2, 3) << scale, 0, centre_px.x() - scale * 0.5 * (rock.cols - 1), 0, scale,
                     centre_px.y() - scale * 0.5 * (rock.rows - 1));
  cv::Mat warped, warped_mask;
  cv::warpAffine(rock, warped, M, ground.size(), cv::INTER_LINEAR);
  cv::warpAffine(mask, warped_mask, M, ground.size(), cv::INTER_LINEAR);
  warped.copyTo(out, warped_mask > 127);
  return out;
}

cv::Mat Rock() {
  cv::Mat r = Terrain(40, 48, 11);
  r = r * 1.6 - 40;  // brighter, more contrast than the ground
  return r;
}

TEST(RbfTracker, FollowsAMovingTargetWithinAPixel) {
  const cv::Mat ground = Terrain(240, 320, 5), rock = Rock();
  core::Vec2 truth(150, 120);
  auto t = RbfTracker::Start(Frame(ground, rock, truth), truth, {});
  ASSERT_TRUE(t) << t.error();
  double worst = 0.0;
  for (int k = 1; k <= 20; ++k) {
    truth += core::Vec2(3.0 * std::cos(0.4 * k), 2.0 + std::sin(0.7 * k));  // up to ~4 px a frame
    const RbfUpdate u = t->Update(Frame(ground, rock, truth));
    ASSERT_TRUE(u.found) << "frame " << k << ", hits " << u.hits;
    EXPECT_GE(u.hits, 3);
    worst = std::max(worst, (u.center_px - truth).norm());
  }
  std::printf("rbf: worst %.2f px over 20 frames, %d neurons\n", worst, t->network().Count(1));
  EXPECT_LT(worst, 1.0);
}

TEST(RbfTracker, LostTargetEnlargesTheSearchThenIsFoundAgain) {
  const cv::Mat ground = Terrain(240, 320, 5), rock = Rock();
  const core::Vec2 start(160, 120);
  auto t = RbfTracker::Start(Frame(ground, rock, start), start, {});
  ASSERT_TRUE(t);
  // The target hidden (another vehicle crosses the view): lost, the search grows 12, 18, 27.
  const cv::Mat hidden = Terrain(240, 320, 99);
  RbfUpdate u = t->Update(hidden);
  EXPECT_FALSE(u.found);
  EXPECT_EQ(u.search_radius_px, 12);
  EXPECT_EQ(u.center_px, start);
  u = t->Update(hidden);
  EXPECT_EQ(u.search_radius_px, 18);
  // Back, 20 px away: beyond the first region of search, inside the enlarged one.
  const core::Vec2 back = start + core::Vec2(20, -6);
  u = t->Update(Frame(ground, rock, back));
  EXPECT_EQ(u.search_radius_px, 27);
  ASSERT_TRUE(u.found);
  EXPECT_LT((u.center_px - back).norm(), 1.0);
  EXPECT_EQ(t->Update(Frame(ground, rock, back)).search_radius_px, 12);  // reset once found
  // Stop as the reaction: reported, the region kept.
  RbfTrackerParams stop;
  stop.lost_reaction = LostReaction::kStop;
  auto s = RbfTracker::Start(Frame(ground, rock, start), start, stop);
  ASSERT_TRUE(s);
  u = s->Update(hidden);
  EXPECT_FALSE(u.found);
  EXPECT_EQ(u.reaction, LostReaction::kStop);
  EXPECT_EQ(s->Update(hidden).search_radius_px, 12);
}

// The rover closing in: the target grows 4 % a frame (1.8x over 15 frames). The first
// neuron's response weakens and the learning policy adds neurons; the track holds.
TEST(RbfTracker, LearnsNewNeuronsAsTheTargetGrows) {
  const cv::Mat ground = Terrain(240, 320, 5), rock = Rock();
  const core::Vec2 centre(160, 120);
  auto t = RbfTracker::Start(Frame(ground, rock, centre), centre, {});
  ASSERT_TRUE(t);
  int learned = 0;
  double scale = 1.0, worst = 0.0;
  for (int k = 1; k <= 15; ++k) {
    scale *= 1.04;
    const RbfUpdate u = t->Update(Frame(ground, rock, centre, scale));
    ASSERT_TRUE(u.found) << "frame " << k << " at scale " << scale << ": " << u.hits << " hits";
    learned += u.learned;
    worst = std::max(worst, (u.center_px - centre).norm());
  }
  std::printf("rbf growing: %d neurons learned, worst %.2f px\n", learned, worst);
  EXPECT_GE(learned, 1);
  EXPECT_EQ(t->network().Count(1), 1 + learned);
  // Each new neuron is learnt where the track is (up to about a pixel off, the first test's
  // error), so the error can add up by that much per neuron: measured 2.37 px after two.
  EXPECT_LT(worst, 1.0 + learned);
}

TEST(RbfTracker, BadParametersAndStartsAreErrors) {
  RbfTrackerParams p;
  p.strong_hits = 2;  // not above weak
  EXPECT_FALSE(p.Validate());
  p = {};
  p.max_search_radius_px = 5;
  EXPECT_FALSE(p.Validate());
  const cv::Mat img = Terrain(60, 80, 1);
  EXPECT_FALSE(RbfTracker::Start(img, core::Vec2(2, 2), {}).has_value());  // the region leaves the frame
  EXPECT_FALSE(ParseLostReaction("panic").has_value());
}

// D* against a pinhole's exact projection: features 0.4 m apart, designated at 8 m,
// seen from 8 m down to 1 m (f = 600 px, k2 = 1 / f at the centre). A pinhole's pixels
// are linear in tan, not in angle, so C / (x2 - x1) stays within 0.5 % while the angle
// form A / tan(k2 (x2 - x1)) reads short by the tan's growth: A / tan(a / d) exactly
// (5.3 % at 1 m, where the pair spans 23 deg; seed 003: k2 is not constant off-centre).
TEST(TwoFeatureRange, DistanceFromTheFeaturesSeparation) {
  const double f = 600.0, a = 0.4, k2 = 1.0 / f;
  auto separation = [&](double d) { return f * a / d; };  // x2 - x1 of points at +-a/2
  const auto r = TwoFeatureRange::Designate(8.0, separation(8.0), k2);
  ASSERT_TRUE(r) << r.error();
  for (double d : {8.0, 6.0, 4.0, 2.0, 1.0}) {
    EXPECT_NEAR(*r->DistanceM(separation(d)), 8.0 * std::tan(a / 8.0) / std::tan(a / d), 1e-9) << d;
    EXPECT_NEAR(*r->SmallAngleDistanceM(separation(d)), d, 0.005 * d) << d;
  }
  EXPECT_NEAR(r->C(), 8.0 * std::tan(k2 * separation(8.0)) * f, 1e-9);
  EXPECT_FALSE(r->DistanceM(0.0).has_value());
  EXPECT_FALSE(TwoFeatureRange::Designate(8.0, -30.0, k2).has_value());  // right feature left of the left one
  EXPECT_FALSE(TwoFeatureRange::Designate(0.0, 30.0, k2).has_value());
}

// dY follows the roll: a level pair 100 px apart seen with 3 deg of roll has dY = 100 tan 3
// deg, residual 0; a feature that jumped 6 px down leaves a 6 px residual.
TEST(TwoFeatureRange, RollResidualFlagsAJump) {
  const double roll = 3.0 * 3.14159265358979 / 180.0;
  const core::Vec2 p1(100, 120), p2(200, 120 + 100 * std::tan(roll));
  const auto g = MeasureTwoFeatures(p1, p2, roll);
  EXPECT_NEAR(g.dx_px, 100.0, 1e-12);
  EXPECT_NEAR(g.roll_residual_px, 0.0, 1e-9);
  EXPECT_NEAR(MeasureTwoFeatures(p1, p2 + core::Vec2(0, 6), roll).roll_residual_px, 6.0, 1e-9);
}

}  // namespace
}  // namespace homing::tracker::target
