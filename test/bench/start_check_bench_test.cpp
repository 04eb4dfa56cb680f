// The start check's rates on generated satellites of the tuning split (a short version of
// `homing bench startcheck`, whose full run on the test split is in docs/results/).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "homing/bench/start_check_bench.hpp"

namespace homing::bench {
namespace {

TEST(StartCheckBench, AcceptsTheTruthAndRejectsWrongLocksOnTuningSatellites) {
  const auto dir = std::filesystem::temp_directory_path() / "homing_start_check_bench_test";
  std::filesystem::create_directories(dir);
  const auto text =
      RunStartCheckBench(dir, {.first_seed = 0, .satellites = 6, .views = 4, .wrong_per_view = 4, .near_per_view = 2});
  ASSERT_TRUE(text) << text.error().message();
  const auto j = nlohmann::json::parse(*text);
  EXPECT_EQ(j["split"], "tuning");
  ASSERT_EQ(j["views"].size(), 4u);
  for (const auto& v : j["views"]) {
    EXPECT_EQ(v["starts"], 6);
    EXPECT_EQ(v["accepted"], 6) << "at " << v["distance_m"] << " m";  // at the exact true pose, every one
    EXPECT_EQ(v["wrong_locks"].get<int>() + v["recovered"].get<int>(), 24);
    EXPECT_EQ(v["near_starts"], 12);
    EXPECT_GE(v["near_tracked_wrong"], v["near_normal_wrong"]);
  }
  EXPECT_GT(j["wrong_locks"].get<int>(), 60);
  EXPECT_GE(j["rejection"].get<double>(), 0.95);
  std::ifstream samples(dir / "samples.csv");
  std::stringstream all;
  all << samples.rdbuf();
  const std::string csv = all.str();
  // header; per view a truth, four wrong and two near starts
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 6 * 4 * 7);
  // From 2 % / 3 deg (realistic.yaml's start), the first frame's search reaches the truth
  // on most starts, scored against the truth in samples.csv's errors (the pose it reached).
  std::istringstream lines(csv);
  std::string line;
  int near = 0, within = 0;
  while (std::getline(lines, line)) {
    if (!line.starts_with("near,")) continue;
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 10u) << line;
    ++near;
    within += f[4] == "1" && std::stod(f[5]) <= 1.0 && std::stod(f[6]) <= 2.0 ? 1 : 0;
  }
  EXPECT_EQ(near, 48);
  EXPECT_DOUBLE_EQ(j["acquired_from_near_starts"].get<double>(), within / 48.0);
  EXPECT_GE(within, 44);
}

}  // namespace
}  // namespace homing::bench
