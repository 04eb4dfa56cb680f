// Seed 003's continuous drive in short: one run on hard ground and one on the sandy
// slope from 3.5 m, HVMean and NCC; the RBF tracker reaches the rock on both, the
// features within a few pixels of their true projections, D* at the goal within the
// tolerance of the true distance, and on the slope the encoders overstate the distance
// by the slip while vision does not. The scenario file's errors name their field.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "homing/scenarios/nn_drive.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "scenario_config.hpp"
#include "test_dir.hpp"

namespace homing::scenarios {
namespace {

NnDriveConfig ShortNnDrive() {
  NnDriveConfig c;
  c.world.terrain.size_m = 16.0;
  sim::RockPlacement rock;
  rock.rock.radii_m = core::Vec3(0.45, 0.65, 0.42);
  rock.rock.bumpiness = 0.15, rock.rock.seed = 3;
  c.world.rocks = {rock};
  c.start_distance_m = 3.5;
  c.extractors = {"HVMean", "NCC"};
  c.surfaces = {{"hard", models::TerrainType::kFlat, 0.0, 0.0, 0.01, 1},
                {"sandy_slope", models::TerrainType::kShallowIncline, 8.0, 0.25, 0.05, 1}};
  return c;
}

TEST(NnDrive, TheRbfTrackerSteersToTheRockAndSeesTheSlip) {
  const auto campaign = RunNnDrive(ShortNnDrive());
  ASSERT_TRUE(campaign) << campaign.error().ToString();
  ASSERT_EQ(campaign->runs.size(), 4u);
  for (const auto& r : campaign->runs) {
    std::printf("%s %s: %zu frames, %d lost, %d neurons, end %s at %.2f m (D* %.2f), slip %.1f %%\n",
                r.extractor.c_str(), r.surface.c_str(), r.frames.size(), r.lost_frames, r.neurons, r.end_reason.c_str(),
                r.final_true_distance_m, r.final_d_star_m, r.slip_pct_mean);
    if (r.extractor != "HVMean") continue;
    EXPECT_TRUE(r.reached_target) << r.surface << ": " << r.end_reason;
    EXPECT_LT(std::abs(r.final_true_distance_m - 1.2), 0.3);
    double worst = 0.0;
    for (const auto& f : r.frames) worst = std::max({worst, f.error1_px, f.error2_px});
    EXPECT_LT(worst, 5.0) << r.surface;  // wrong_px: never wrong on the way
    EXPECT_GE(r.neurons, 2);             // one per feature at least
  }
  // The slope: a quarter of each step slips; the encoders count it, D* does not.
  const auto& slope = campaign->runs[1];
  ASSERT_EQ(slope.surface, "sandy_slope");
  const auto& end = slope.frames.back();
  EXPECT_NEAR(slope.slip_pct_mean, 25.0, 5.0);
  EXPECT_GT(end.wheel_distance_m, 1.2 * end.true_travelled_m);
  EXPECT_NEAR(end.vision_distance_m, end.true_travelled_m, 0.15 * end.true_travelled_m);
  const auto j = nlohmann::json::parse(NnDriveSummaryJson(*campaign));
  EXPECT_EQ(j["kind"], "nn_tracker");
  ASSERT_EQ(j["extractors"].size(), 4u);
  for (const char* key : {"name", "run", "frames", "lost", "neurons", "reached_target"})
    EXPECT_TRUE(j["extractors"][0].contains(key)) << key;
  EXPECT_EQ(j["table"][0]["name"], "HVMean");
  EXPECT_TRUE(j["table"][0]["hits_flag_loss"].contains("recall"));
}

// A recording holds exactly the frames the drive's trackers saw: replayed through the RBF
// tracker, sharing one reduced frame between the two features (RbfFrame) as the drive
// does, they put the features where the drive's frames say, frame by frame.
TEST(NnDrive, ARecordingReplaysToTheSameTracks) {
  NnDriveConfig c = ShortNnDrive();
  c.extractors = {"HVMean"};
  const auto rec = RecordNnDrive(c, 0, 0, "HVMean");
  ASSERT_TRUE(rec) << rec.error().ToString();
  ASSERT_EQ(rec->frames.size(), rec->run.frames.size());
  ASSERT_GT(rec->frames.size(), 30u);
  auto t1 = tracker::target::RbfTracker::Start(rec->frames[0], rec->px1, c.rbf);
  auto t2 = tracker::target::RbfTracker::Start(rec->frames[0], rec->px2, c.rbf);
  ASSERT_TRUE(t1 && t2);
  double scale = 1.0;
  for (std::size_t k = 1; k < rec->frames.size(); ++k) {
    const NnDriveFrame& last = rec->run.frames[k - 1];
    if (last.d_star_m > 0) scale = std::max(1.0, rec->designated_distance_m / last.d_star_m);
    const tracker::target::RbfFrame frame(rec->frames[k], scale);
    const auto a = t1->Update(frame), b = t2->Update(frame);
    ASSERT_NEAR((a.center_px - rec->run.frames[k].p1_px).norm(), 0.0, 1e-9) << "frame " << k;
    ASSERT_NEAR((b.center_px - rec->run.frames[k].p2_px).norm(), 0.0, 1e-9) << "frame " << k;
    // The truth kept for scoring is the drive's: its errors are distances to it.
    EXPECT_NEAR((a.center_px - rec->true1_px[k]).norm(), rec->run.frames[k].error1_px, 1e-9);
  }
}

// The loop carries out the configured reaction to a lost feature: with a weak threshold
// no response reaches, both features are lost from the first update; `stop` ends the
// drive there, `back_up` reverses each frame (the rock's true distance grows by the step
// while the encoders count it) until max_lost_frames.
TEST(NnDrive, TheLostReactionIsCarriedOut) {
  NnDriveConfig c = ShortNnDrive();
  c.extractors = {"HVMean"};
  c.surfaces.resize(1);
  c.rbf.weak_hits = 5000, c.rbf.strong_hits = 6000;  // never found
  c.rbf.lost_reaction = tracker::target::LostReaction::kStop;
  const auto stopped = RunNnDrive(c);
  ASSERT_TRUE(stopped) << stopped.error().ToString();
  EXPECT_EQ(stopped->runs[0].end_reason, "stopped: a feature lost");
  EXPECT_EQ(stopped->runs[0].frames.size(), 2u);
  c.rbf.lost_reaction = tracker::target::LostReaction::kBackUp;
  c.max_lost_frames = 6;
  const auto backed = RunNnDrive(c);
  ASSERT_TRUE(backed) << backed.error().ToString();
  const auto& r = backed->runs[0];
  EXPECT_EQ(r.end_reason, "lost");
  ASSERT_EQ(r.frames.size(), 7u);  // the designation, one step forward, five back (the sixth lost frame ends it)
  const double step = c.speed_m_s / c.frame_rate_hz;
  for (std::size_t k = 2; k < r.frames.size(); ++k)
    EXPECT_NEAR(r.frames[k].true_distance_m - r.frames[k - 1].true_distance_m, step, 0.1 * step) << k;
  EXPECT_NEAR(r.frames.back().wheel_distance_m, 6 * step, 1e-9);
  EXPECT_FALSE(r.reached_target);
}

TEST(NnDrive, ScenarioFileErrorsNameTheField) {
  const testutil::TestDir dir("nn_drive_yaml");
  auto load = [&](const std::string& text) {
    std::ofstream(dir / "s.yaml") << text;
    return LoadScenario(dir / "s.yaml");
  };
  auto ok = load(
      "kind: nn_tracker\nextractors: [HV, NCC]\ngoal_extractor: HV\nrbf: {lost_reaction: stop}\ndrive: {k1: 0.3}\n");
  ASSERT_TRUE(ok) << ok.error().ToString();
  auto unjudged = load("kind: nn_tracker\nextractors: [HV, NCC]\n");  // the goal's HVMean is not run
  ASSERT_FALSE(unjudged);
  EXPECT_EQ(unjudged.error().field, "goal_extractor");
  const auto& c = testutil::ConfigOf<NnDriveConfig>(*ok);
  EXPECT_EQ(c.extractors.size(), 2u);
  EXPECT_EQ(c.rbf.lost_reaction, tracker::target::LostReaction::kStop);
  EXPECT_EQ(c.k1, 0.3);
  auto speed = load("kind: nn_tracker\ndrive:\n  k1: 0.3\n  speed_m_s: -1\n");
  ASSERT_FALSE(speed);
  EXPECT_EQ(speed.error().field, "drive.speed_m_s");
  EXPECT_EQ(speed.error().line, 4);
  auto reaction = load("kind: nn_tracker\nrbf:\n  lost_reaction: panic\n");
  ASSERT_FALSE(reaction);
  EXPECT_EQ(reaction.error().field, "rbf.lost_reaction");
  auto extractor = load("kind: nn_tracker\nextractors: [HVMax]\n");
  ASSERT_FALSE(extractor);
  EXPECT_EQ(extractor.error().field, "extractors");
  auto typo = load("kind: nn_tracker\ndrive: {speed: 1}\n");
  ASSERT_FALSE(typo);
  EXPECT_EQ(typo.error().field, "drive.speed");
  auto terrain = load("kind: nn_tracker\nsurfaces:\n  - {name: mud, terrain: swamp}\n");
  ASSERT_FALSE(terrain);
  EXPECT_EQ(terrain.error().field, "surfaces[0].terrain");
}

// One range per field, declared with the field: the reader and Validate() say the same,
// and Validate() of a configuration built in code names the field as a typed error.
TEST(NnDrive, EachDriveFieldHasOneRange) {
  const testutil::TestDir dir("nn_drive_ranges");
  std::ofstream(dir / "s.yaml") << "kind: nn_tracker\ndrive:\n  frame_rate_hz: 200\n";
  const auto read = LoadScenario(dir / "s.yaml");
  ASSERT_FALSE(read);
  EXPECT_EQ(read.error().field, "drive.frame_rate_hz");
  EXPECT_EQ(read.error().line, 3);
  EXPECT_NE(read.error().message.find("[0.1, 100] Hz"), std::string::npos) << read.error().message;
  NnDriveConfig valid;
  valid.world.rocks = {sim::RockPlacement{}};  // the target rock, as the reader adds it
  ASSERT_TRUE(valid.Validate()) << valid.Validate().error().ToString();
  NnDriveConfig c = valid;
  c.frame_rate_hz = 200.0;
  const auto checked = c.Validate();
  ASSERT_FALSE(checked);
  EXPECT_EQ(checked.error().field, "drive.frame_rate_hz");
  EXPECT_NE(checked.error().message.find("[0.1, 100] Hz"), std::string::npos) << checked.error().message;
  c = valid;
  c.goal_distance_m = 7.0;  // beyond the start: a rule between two fields, at the one that breaks it
  ASSERT_FALSE(c.Validate());
  EXPECT_EQ(c.Validate().error().field, "drive.goal_distance_m");
}

}  // namespace
}  // namespace homing::scenarios
