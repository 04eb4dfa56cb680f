// `homing bench mesh` on a small mesh: both formats load to a tracker, derive the same
// bands, and the bench leaves no input files behind (its full run is in docs/results/).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "homing/bench/mesh_bench.hpp"

namespace homing::bench {
namespace {

TEST(MeshBench, LoadsBothFormatsToTheSameBands) {
  const auto dir = std::filesystem::temp_directory_path() / "homing_mesh_bench_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto text = RunMeshBench(dir, {.boxes = 1500, .repeats = 1});
  ASSERT_TRUE(text) << text.error().message();
  const auto j = nlohmann::json::parse(*text);
  EXPECT_GT(j["triangles"].get<int>(), 12 * 1500);
  EXPECT_TRUE(j["met"].is_null());  // the target is a 10^6-triangle mesh's
  const auto& obj = j["obj"]["median"]["band_lines"];
  const auto& stl = j["stl"]["median"]["band_lines"];
  ASSERT_EQ(obj.size(), 2u);
  ASSERT_EQ(stl.size(), 2u);
  EXPECT_GT(obj[0].get<int>(), 10);     // the far band: the satellite's structure
  EXPECT_GT(obj[1].get<int>(), 1500);   // the near band: the detail too
  for (int band = 0; band < 2; ++band)  // OBJ's six decimals against STL's floats: a few edges differ
    EXPECT_NEAR(obj[band].get<double>(), stl[band].get<double>(), 0.01 * stl[band].get<double>() + 2);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) EXPECT_EQ(entry.path().filename(), "bench.json");
}

}  // namespace
}  // namespace homing::bench
