// kind: rover end to end on rendered images: a short straight traverse at the
// large rock (6 m to 3.5 m), the flown tracker (template scale and roll) against pure
// NCC on the same images, scored against the true projection of each target.
#include <gtest/gtest.h>

#include <set>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "homing/scenarios/navcam_rig.hpp"
#include "homing/scenarios/rover.hpp"
#include "homing/scenarios/rover_data_set.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "scenario_config.hpp"
#include "test_dir.hpp"

namespace homing::scenarios {
namespace {

RoverConfig ShortStraight() {
  RoverConfig c;
  c.world.terrain.size_m = 20.0;
  sim::RockPlacement rock;
  rock.rock.radii_m = core::Vec3(0.45, 0.65, 0.42);
  rock.rock.seed = 3;
  c.world.rocks = {rock};
  c.start_distance_m = 6.0;
  c.end_distance_m = 3.5;
  c.step_fraction = 0.10;
  c.skips = {0};
  c.targets = 4;
  c.trackers = DefaultRoverTrackers();
  return c;
}

TEST(Rover, FlownTrackerFollowsEveryTargetWithinOneCentimetre) {
  RoverConfig c = ShortStraight();
  c.peers = {RoverPeerConfig{.name = "kcf", .type = "kcf", .box_px = 21, .tuned = false}};  // the peer's path
  const auto run = RunRover(c);
  ASSERT_TRUE(run) << run.error().ToString();
  EXPECT_GE(run->stops, 6);
  int flown = 0;
  for (const auto& r : run->runs) {
    if (r.tracker != "flown") continue;
    ++flown;
    EXPECT_TRUE(r.tracked) << "target " << r.target << ": " << r.final_error_cm << " cm " << r.designation_error;
    EXPECT_FALSE(r.failed);
    EXPECT_LT(r.final_error_cm, 1.0);
    EXPECT_LT(r.final_3d_error_cm, 3.0);  // eq. 1 at 3.5 m is 4.7 cm (3 sigma)
    ASSERT_FALSE(r.updates.empty());
    EXPECT_NEAR(r.updates.front().scale, 1.0 / 0.9, 0.03);  // eq. 6 for 10 % steps
  }
  EXPECT_EQ(flown, 4);
  const auto j = nlohmann::json::parse(RoverSummaryJson(*run));
  EXPECT_EQ(j["kind"], "rover");
  // ncc, ncc_scale, flown, fdd, flown_affine, flown_fit, flown_fit_affine, then the peer
  ASSERT_EQ(j["table"].size(), 8u);
  EXPECT_EQ(j["table"][7]["tracker"], "kcf");
  EXPECT_EQ(j["table"][7]["peer"], true);
  for (const auto& row : j["table"]) {
    for (const char* key : {"tracker", "step_pct", "targets", "tracked", "final_error_cm_mean", "final_error_cm_max"})
      EXPECT_TRUE(row.contains(key)) << key;
  }
  EXPECT_TRUE(j["ms_per_update"].contains("mean"));
  EXPECT_FALSE(run->subframe_strip.empty());
}

// Seed 001 5.2 in short: a crab arc of 20 deg at 5 m in 10 deg steps, facing the rock;
// four face targets and one on the occluding boundary, flown and flown_affine; CSRT as the
// peer on the same images.
// The traverse runs on the one loop: one record per stop, the rock's frame in the rover's
// against the truth. The first stop's estimate is exact; with slip and no heading error on
// level ground the attitude stays exact, so the record's position error is the rover's
// odometry error (an independent sum of the same traverse).
TEST(Rover, TheTraverseRecordsThePoseEstimateAtEveryStop) {
  RoverConfig c = ShortStraight();
  c.slip_mean = 0.2, c.slip_sigma = 0.0, c.heading_sigma_deg = 0.0;
  auto world = sim::RoverWorld::Create(c.world);
  ASSERT_TRUE(world.has_value());
  const NavcamRig rig(c.navcam);
  auto data = CollectDataSet(c, *world, rig);
  ASSERT_TRUE(data.has_value()) << data.error().message();
  ASSERT_GE(data->stops.size(), 3u);
  ASSERT_EQ(data->traverse.size(), data->stops.size());
  for (const FrameRecord& f : data->traverse) {
    ASSERT_TRUE(f.truth.has_value());
    EXPECT_EQ(f.state, FrameState::kNormal);
    EXPECT_TRUE(f.estimate.oriented());
  }
  const FrameRecord& first = data->traverse.front();
  EXPECT_LT((first.estimate.position() - first.truth->position()).norm(), 1e-9);
  const FrameRecord& last = data->traverse.back();
  const core::Vec3 err_pct(last.err_pct[0], last.err_pct[1], last.err_pct[2]);
  EXPECT_GT(data->odometry_error_m, 0.05);  // 20 % slip over metres
  EXPECT_NEAR(err_pct.norm() * last.distance_m / 100.0, data->odometry_error_m, 1e-3 * data->odometry_error_m);
  EXPECT_NEAR(last.distance_m, (last.truth->position()).norm(), 1e-12);
}

TEST(Rover, CrabArcKeepsFaceTargetsAndFlagsTheBoundaryOne) {
  RoverConfig c = ShortStraight();
  c.motion = RoverMotion::kCrab;
  c.start_distance_m = 5.0;
  c.arc_deg = 20.0, c.step_deg = 10.0;
  c.boundary_targets = 1;
  c.trackers = {DefaultRoverTrackers()[2], DefaultRoverTrackers()[4]};  // flown, flown_affine
  c.peers = {RoverPeerConfig{.name = "csrt", .type = "csrt", .box_px = 21, .tuned = false}};
  const auto run = RunRover(c);
  ASSERT_TRUE(run) << run.error().ToString();
  EXPECT_EQ(run->stops, 3);
  ASSERT_EQ(c.trackers[1].name, "flown_affine");
  int boundary = 0, peer = 0;
  for (const auto& r : run->runs) {
    EXPECT_NEAR(r.step_deg, 10.0, 1e-12);
    EXPECT_NEAR(r.step_pct, 100.0 * 2.0 * std::sin(5.0 * core::kDeg), 1e-9);  // the chord over the radius
    if (r.peer) {
      ++peer;
      ASSERT_FALSE(r.updates.empty());
      EXPECT_TRUE(std::isfinite(r.final_error_cm));
      EXPECT_TRUE(std::isnan(r.updates.back().p_c.x()));  // 2-D only: no 3-D claimed
      continue;
    }
    if (r.boundary) {
      ++boundary;
      continue;
    }
    EXPECT_TRUE(r.tracked) << r.tracker << " target " << r.target << ": " << r.final_error_cm << " cm";
    // The affine stage confirms every face target at both stops (its warp carried from the
    // first stop into the second).
    if (r.tracker == "flown_affine") {
      for (const auto& u : r.updates) EXPECT_GE(u.affine_stages, 1) << "target " << r.target;
    }
  }
  EXPECT_EQ(boundary, 2);
  EXPECT_EQ(peer, 5);
  const auto j = nlohmann::json::parse(RoverSummaryJson(*run));
  EXPECT_EQ(j["motion"], "crab");
  ASSERT_EQ(j["table"].size(), 3u);
  EXPECT_EQ(j["table"][0]["boundary_targets"], 1);
  EXPECT_EQ(j["table"][2]["peer"], true);
}

// Seed 001 5.3 in short: turning in place 30 deg in 15 deg steps, the mast's pan
// compensating, the image barely changes: every target tracked, its template roll small.
TEST(Rover, TurnInPlaceIsCompensatedByThePan) {
  RoverConfig c = ShortStraight();
  c.motion = RoverMotion::kTurnInPlace;
  c.start_distance_m = 5.0;
  c.arc_deg = 30.0, c.step_deg = 15.0;
  c.trackers = {DefaultRoverTrackers()[2]};
  const auto run = RunRover(c);
  ASSERT_TRUE(run) << run.error().ToString();
  EXPECT_EQ(run->stops, 3);
  for (const auto& r : run->runs) {
    EXPECT_TRUE(r.tracked) << "target " << r.target << ": " << r.final_error_cm << " cm";
    EXPECT_NEAR(r.step_pct, 0.0, 1e-12);
    for (const auto& u : r.updates) {
      EXPECT_NEAR(u.scale, 1.0, 0.01);  // the distance does not change
      EXPECT_LT((u.left_px - u.predicted_px).norm(), 20.0);
    }
  }
}

// Seed 000's fault table on one short traverse (7 m to 3.5 m, stops 0-8; update k is
// stop k + 1): each fault ends in its documented state, and never in a false success.
// Seed 001 4.5: exposure over the subframe around the target, 12-bit output. A cloud cuts
// the sun to 15 % at stops 2-3: with subframe control the target's subframe stays at its
// level (the exposure rises instead) and the flown tracker keeps both targets; with a
// fixed exposure the subframe darkens to under half its level.
TEST(Rover, SubframeExposureHoldsTheTargetLevelThroughACloud) {
  RoverConfig c = ShortStraight();
  c.targets = 2;
  c.trackers = {FlownTracker()};
  c.faults = {{.kind = RoverFault::Kind::kCloud, .first_stop = 2, .last_stop = 3, .sun_fraction = 0.15}};
  c.navcam.bit_depth = 12;
  c.navcam.subframe_exposure = true;
  const auto controlled = RunRover(c);
  ASSERT_TRUE(controlled) << controlled.error().ToString();
  const auto& level = controlled->subframe_fraction;
  const auto& exposure = controlled->exposure_electrons_per_radiance;
  ASSERT_GE(level.size(), 5u);
  for (double f : level) EXPECT_NEAR(f, c.navcam.exposure_target_fraction, 0.04);
  EXPECT_GT(exposure[2], 2.5 * exposure[1]);  // the cloud: the exposure rises
  EXPECT_LT(exposure[4], 0.5 * exposure[3]);  // and falls back after it
  for (const auto& row : controlled->table) EXPECT_EQ(row.tracked, row.targets) << row.tracker;
  // 12 bits: the subframe holds far more than 256 grey levels.
  cv::Mat centre;
  controlled->first_left(cv::Rect(432, 304, 161, 161)).convertTo(centre, CV_16U, 4095.0);
  std::set<int> levels(centre.begin<std::uint16_t>(), centre.end<std::uint16_t>());
  EXPECT_GT(levels.size(), 400u);

  c.navcam.subframe_exposure = false;
  c.navcam.bit_depth = 8;
  const auto fixed = RunRover(c);
  ASSERT_TRUE(fixed) << fixed.error().ToString();
  EXPECT_LT(fixed->subframe_fraction[2], 0.5 * fixed->subframe_fraction[1]);
  EXPECT_EQ(fixed->exposure_electrons_per_radiance[2], fixed->exposure_electrons_per_radiance[1]);
}

TEST(Rover, FaultsEndInTheirDocumentedStates) {
  RoverConfig c = ShortStraight();
  c.start_distance_m = 7.0;
  c.targets = 2;
  c.trackers = {DefaultRoverTrackers()[2]};  // flown
  c.faults = {{.kind = RoverFault::Kind::kRightDropout, .first_stop = 1, .last_stop = 1},
              {.kind = RoverFault::Kind::kLeftDropout, .first_stop = 3, .last_stop = 3},
              {.kind = RoverFault::Kind::kOcclusion, .first_stop = 5, .last_stop = 7}};
  const auto run = RunRover(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->stops, 9);
  ASSERT_EQ(run->runs.size(), 2u);
  for (const auto& r : run->runs) {
    ASSERT_EQ(r.updates.size(), 7u);  // the last one FAILED: the run ends there
    // Right image lost: no stereo (criterion 2), LOST, the 3-D point kept, the 2-D track on.
    EXPECT_EQ(r.updates[0].status.state, core::TrackerState::kLost) << r.updates[0].loss;
    EXPECT_NE(r.updates[0].loss.find("stereo"), std::string::npos) << r.updates[0].loss;
    EXPECT_LT((r.updates[0].left_px - r.truth_px[0]).norm(), 3.0);
    EXPECT_EQ(r.updates[1].status.state, core::TrackerState::kNormal);
    // Left image lost: NCC fails (criterion 1), the pose estimate carries the target.
    EXPECT_EQ(r.updates[2].status.state, core::TrackerState::kLost);
    EXPECT_NE(r.updates[2].loss.find("ncc"), std::string::npos) << r.updates[2].loss;
    EXPECT_EQ(r.updates[2].left_px, r.updates[2].predicted_px);
    EXPECT_EQ(r.updates[2].p_s, r.updates[1].p_s);
    EXPECT_EQ(r.updates[3].status.state, core::TrackerState::kNormal);
    EXPECT_LT((r.updates[3].left_px - r.truth_px[3]).norm(), 3.0);  // found again
    // The rock occluded for three stops: LOST, LOST, FAILED (N = 2), never tracked.
    EXPECT_EQ(r.updates[4].status.state, core::TrackerState::kLost);
    EXPECT_EQ(r.updates[5].status.state, core::TrackerState::kLost);
    EXPECT_EQ(r.updates[6].status.state, core::TrackerState::kFailed);
    EXPECT_TRUE(r.failed);
    EXPECT_FALSE(r.tracked);
  }
}

// Seed 001 section 3's 3-D designation: a site-frame point from a map 2 cm off; the
// tracker projects it, cuts its template there and follows that surface point.
TEST(Rover, SitePointDesignationTracksWhereThePointProjects) {
  RoverConfig c = ShortStraight();
  c.trackers = {DefaultRoverTrackers()[2]};  // flown
  const auto by_pixel = RunRover(c);
  c.designation = RoverConfig::Designation::kSitePoint;
  c.designation_sigma_m = 0.02;
  const auto by_point = RunRover(c);
  ASSERT_TRUE(by_pixel && by_point);
  ASSERT_EQ(by_point->runs.size(), by_pixel->runs.size());
  for (std::size_t i = 0; i < by_point->runs.size(); ++i) {
    const auto& r = by_point->runs[i];
    EXPECT_TRUE(r.tracked) << "target " << r.target << ": " << r.final_error_cm << " cm " << r.designation_error;
    // 2 cm at 6 m is about 4 px per axis: the designated pixels moved.
    EXPECT_GT((r.designated_px - by_pixel->runs[i].designated_px).norm(), 0.5);
  }
}

TEST(Rover, BadConfigurationsAreRejected) {
  RoverConfig c = ShortStraight();
  c.target_rock = 3;
  EXPECT_EQ(RunRover(c).error().kind, core::ErrorKind::kBadInput);
  c = ShortStraight();
  c.end_distance_m = 7.0;
  EXPECT_EQ(RunRover(c).error().kind, core::ErrorKind::kBadInput);
}

TEST(Rover, ScenarioFileErrorsNameLineColumnAndField) {
  const testutil::TestDir dir("rover_yaml");
  auto load = [&](const std::string& text) {
    std::ofstream(dir / "s.yaml") << text;
    return LoadScenario(dir / "s.yaml");
  };
  auto ok = load(
      "kind: rover\nmotion:\n  step_fraction: 0.08\n  skips: [0, 2]\ntrackers:\n  - {name: f, warp: scale}\n"
      "goal_tracker: f\n");
  ASSERT_TRUE(ok) << ok.error().ToString();
  const auto& c = testutil::ConfigOf<RoverConfig>(*ok);
  EXPECT_EQ(c.goal_tracker, "f");
  // A goal that names no configuration would judge nothing and pass: an error at the list.
  auto unjudged = load("kind: rover\ntrackers:\n  - {name: f, warp: scale}\n");
  ASSERT_FALSE(unjudged);
  EXPECT_EQ(unjudged.error().field, "trackers");
  EXPECT_NE(unjudged.error().message.find("goal_tracker 'flown' is not one of the trackers (f)"), std::string::npos)
      << unjudged.error().message;
  auto misnamed = load("kind: rover\ngoal_tracker: flwn\n");
  ASSERT_FALSE(misnamed);
  EXPECT_EQ(misnamed.error().field, "goal_tracker");
  EXPECT_EQ(misnamed.error().line, 2);
  EXPECT_EQ(c.step_fraction, 0.08);
  EXPECT_EQ(c.skips, (std::vector<int>{0, 2}));
  ASSERT_EQ(c.trackers.size(), 1u);
  EXPECT_EQ(c.trackers[0].params.warp, tracker::target::TemplateWarpMode::kScale);
  auto typo = load("kind: rover\nmotion:\n  step_fractio: 0.1\n");
  ASSERT_FALSE(typo);
  EXPECT_EQ(typo.error().line, 3);
  EXPECT_EQ(typo.error().field, "motion.step_fractio");
  auto warp = load("kind: rover\ntrackers:\n  - {name: x, warp: affine}\n");
  ASSERT_FALSE(warp);
  EXPECT_EQ(warp.error().field, "trackers[0].warp");
  auto terrain = load("kind: rover\nworld:\n  terrain: swamp\n");
  ASSERT_FALSE(terrain);
  EXPECT_EQ(terrain.error().field, "world.terrain");
  EXPECT_FALSE(load("kind: rover\nmotion:\n  skips: [0.5]\n"));
  auto crab = load(
      "kind: rover\nmotion:\n  type: crab\n  start_distance_m: 7\n  arc_deg: 70\n  step_deg: 5\n"
      "targets:\n  count: 11\n  boundary: 1\npeers:\n  - {name: k, type: kcf, box_px: 31, tuned: true}\n");
  ASSERT_TRUE(crab) << crab.error().ToString();
  const auto& cc = testutil::ConfigOf<RoverConfig>(*crab);
  EXPECT_EQ(cc.motion, RoverMotion::kCrab);
  EXPECT_EQ(cc.boundary_targets, 1);
  ASSERT_EQ(cc.peers.size(), 1u);
  EXPECT_EQ(cc.peers[0].box_px, 31);
  EXPECT_TRUE(cc.peers[0].tuned);
  auto peer = load("kind: rover\npeers:\n  - {name: m, type: mosse}\n");
  ASSERT_FALSE(peer);
  EXPECT_EQ(peer.error().field, "peers[0].type");
  EXPECT_EQ(peer.error().line, 3);
  auto motion = load("kind: rover\nmotion:\n  type: spiral\n");
  ASSERT_FALSE(motion);
  EXPECT_EQ(motion.error().field, "motion.type");
  auto twice = load("kind: rover\ntrackers:\n  - {name: a, warp: scale}\npeers:\n  - {name: a, type: kcf}\n");
  EXPECT_FALSE(twice);
}

}  // namespace
}  // namespace homing::scenarios
