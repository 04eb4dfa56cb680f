// A short version of scenarios/rendezvous/translation_sweep.yaml: C2 at 0.5 m along x
// follows at least twice seed 004 Table II's 6.0 px/frame, and the limit is a real
// boundary (the next faster trial of the search failed).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "homing/scenarios/scenario_file.hpp"
#include "homing/scenarios/translation_sweep.hpp"
#include "scenario_config.hpp"

namespace homing::scenarios {
namespace {

TEST(TranslationSweep, ShortSweepFollowsTwiceTheSeedsLimit) {
  auto loaded = LoadScenario(std::string(HOMING_SOURCE_DIR) + "/scenarios/rendezvous/translation_sweep.yaml");
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  TranslationSweepConfig c = testutil::ConfigOf<TranslationSweepConfig>(*loaded);
  c.configurations = {"C2"};
  c.distances_m = {0.5};
  c.axes = {"x"};
  c.travel_px = 48.0;  // short trials; the limit is set by the first, sudden step
  c.resolution_px = 1.0;
  const auto run = RunTranslationSweep(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->limits.size(), 1u);
  const SweepLimit& l = run->limits.front();
  std::printf("C2 0.5 m x: %.2f px/frame (seed %.1f)\n", l.limit_px, l.seed_px);
  EXPECT_DOUBLE_EQ(l.seed_px, 6.0);
  EXPECT_GE(l.limit_px, 2.0 * l.seed_px);
  bool failed_above = false;
  for (const auto& t : run->trials) {
    if (t.speed_px <= l.limit_px) {
      EXPECT_TRUE(t.followed) << t.speed_px;  // every trial at or below the limit was followed
    }
    failed_above = failed_above || (!t.followed && t.speed_px > l.limit_px && t.speed_px <= l.limit_px + 1.0);
  }
  EXPECT_TRUE(failed_above) << "the search must end on a failed trial just above the limit";
  const auto j = nlohmann::json::parse(TranslationSweepSummaryJson(*run));
  EXPECT_EQ(j["kind"], "translation_sweep");
  EXPECT_TRUE(j["all_at_least_2x_seed"].get<bool>());
  EXPECT_GT(j["limits"][0]["real_cm_per_frame"].get<double>(), 2.0 * 16.9);  // Table II: 16.9 cm/frame
}

TEST(TranslationSweep, SeedTableIsTableII) {
  EXPECT_DOUBLE_EQ(SeedTableIiLimit("C1", 0.3, "y"), 3.8);
  EXPECT_DOUBLE_EQ(SeedTableIiLimit("C2", 1.3, "x"), 5.4);
  EXPECT_DOUBLE_EQ(SeedTableIiLimit("C2", 0.7, "x"), 0.0);
}

}  // namespace
}  // namespace homing::scenarios
