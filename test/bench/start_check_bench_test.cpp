// The start check's rates on generated satellites of the tuning split (a short version of
// `homing bench startcheck`, whose full run on the test split is in docs/results/).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "homing/bench/start_check_bench.hpp"

namespace homing::bench {
namespace {

TEST(StartCheckBench, AcceptsTheTruthAndRejectsWrongLocksOnTuningSatellites) {
  const auto dir = std::filesystem::temp_directory_path() / "homing_start_check_bench_test";
  std::filesystem::create_directories(dir);
  const auto text = RunStartCheckBench(dir, {.first_seed = 0, .satellites = 6, .views = 4, .wrong_per_view = 4});
  ASSERT_TRUE(text) << text.error().message();
  const auto j = nlohmann::json::parse(*text);
  EXPECT_EQ(j["split"], "tuning");
  ASSERT_EQ(j["views"].size(), 4u);
  for (const auto& v : j["views"]) {
    EXPECT_EQ(v["starts"], 6);
    EXPECT_EQ(v["accepted"], 6) << "at " << v["distance_m"] << " m";  // at the exact true pose, every one
    EXPECT_EQ(v["wrong_locks"].get<int>() + v["recovered"].get<int>(), 24);
  }
  EXPECT_GT(j["wrong_locks"].get<int>(), 60);
  EXPECT_GE(j["rejection"].get<double>(), 0.95);
  std::ifstream samples(dir / "samples.csv");
  std::stringstream all;
  all << samples.rdbuf();
  const std::string csv = all.str();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 6 * 4 * 5);  // header, a truth and four wrong starts per view
}

}  // namespace
}  // namespace homing::bench
