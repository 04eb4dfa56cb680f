// The `homing` command line: exit codes and error messages for bad input, and that a
// run writes its outputs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_dir.hpp"
#include "text_file.hpp"

namespace {

struct Result {
  int code;
  std::string output;
};

Result RunCli(const std::string& args) {
  const std::string cmd = std::string(HOMING_CLI) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int status = ::pclose(pipe);
  return {WEXITSTATUS(status), out};
}

std::filesystem::path Temp(const std::string& name) {
  static const homing::testutil::TestDir dir("cli");  // removed when the test process exits
  return dir / name;
}

using homing::testutil::Write;

TEST(Cli, VersionAndHelp) {
  EXPECT_EQ(RunCli("--version").code, 0);
  EXPECT_NE(RunCli("--version").output.find("homing 0."), std::string::npos);
  const Result help = RunCli("--help");
  EXPECT_EQ(help.code, 0);
  for (const char* s : {"run", "validate", "bench", "Exit codes"})
    EXPECT_NE(help.output.find(s), std::string::npos) << s;
  EXPECT_EQ(RunCli("--no-such-flag").code, 2);
}

// validate of a .cao lists every element it read, circles and cylinders too.
TEST(Cli, ValidateOfACaoCountsItsCircles) {
  const Result r = RunCli("validate " + std::string(HOMING_SOURCE_DIR) + "/models/data/mockup_near.cao");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("34 points, 4 lines, 6 faces, 0 cylinders, 6 circles"), std::string::npos) << r.output;
}

TEST(Cli, ValidateReportsFileLineAndField) {
  const auto good = Temp("good.yaml");
  Write(good, "kind: point_approach\nmonte_carlo_runs: 2\ncamera:\n  baseline_m: 0.3\n");
  EXPECT_EQ(RunCli("validate " + good.string()).code, 0);

  const auto typo = Temp("typo.yaml");
  Write(typo, "kind: point_approach\ncamera:\n  baselin_m: 0.3\n");
  Result r = RunCli("validate " + typo.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("typo.yaml:3:3: camera.baselin_m: unknown field"), std::string::npos) << r.output;

  const auto bad_value = Temp("bad_value.yaml");
  Write(bad_value, "kind: point_approach\ncamera:\n  baseline_m: -0.2\n");
  r = RunCli("validate " + bad_value.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("bad_value.yaml:3:15: camera.baseline_m: -0.2 is out of range: must be in [0.001, 10] m"),
            std::string::npos)
      << r.output;

  const auto bad_sigma = Temp("bad_sigma.yaml");
  Write(bad_sigma, "kind: rover\ntrackers:\n  - {name: a, subpixel_sigma_px: -1}\n");
  r = RunCli("validate " + bad_sigma.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(
      r.output.find("bad_sigma.yaml:3:34: trackers[0].subpixel_sigma_px: -1 is out of range: must be in [0, 1000] px"),
      std::string::npos)
      << r.output;

  // The fields, each located at its own value.
  const auto bad_calibration = Temp("bad_calibration.yaml");
  Write(bad_calibration, "kind: open_loop\ncalibration_error:\n  focal_pct: 80\n");
  r = RunCli("validate " + bad_calibration.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find(
                "bad_calibration.yaml:3:14: calibration_error.focal_pct: 80 is out of range: must be in [-50, 50] %"),
            std::string::npos)
      << r.output;
  const auto bad_blur = Temp("bad_blur.yaml");
  Write(bad_blur, "kind: closed_loop\nrender:\n  motion_blur_px: -2\n");
  r = RunCli("validate " + bad_blur.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("bad_blur.yaml:3:19: render.motion_blur_px: -2 is out of range: must be in [0, 50] px"),
            std::string::npos)
      << r.output;
  const auto bad_starts = Temp("bad_starts.yaml");
  Write(bad_starts, "kind: open_loop\ninitial_error: {translation_pct: 2, monte_carlo_starts: -3}\n");
  r = RunCli("validate " + bad_starts.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(
      r.output.find(
          "bad_starts.yaml:2:57: initial_error.monte_carlo_starts: -3 is out of range: must be in [0, 10000] starts"),
      std::string::npos)
      << r.output;
  const auto sweep_error = Temp("sweep_error.yaml");
  Write(sweep_error, "kind: translation_sweep\ninitial_error: {rotation_deg: 200}\n");
  r = RunCli("validate " + sweep_error.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(
      r.output.find("sweep_error.yaml:2:31: initial_error.rotation_deg: 200 is out of range: must be in [0, 180] deg"),
      std::string::npos)
      << r.output;

  const auto not_number = Temp("nan.yaml");
  Write(not_number, "kind: point_approach\ntarget:\n  range_m: .nan\n");
  r = RunCli("validate " + not_number.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("target.range_m"), std::string::npos) << r.output;

  const auto broken = Temp("broken.yaml");
  Write(broken, "kind: point_approach\ncamera: [1, 2\n");
  r = RunCli("validate " + broken.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("broken.yaml:"), std::string::npos) << r.output;

  const auto kind = Temp("kind.yaml");
  Write(kind, "kind: teleport\n");
  r = RunCli("validate " + kind.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("unknown kind 'teleport'"), std::string::npos) << r.output;

  r = RunCli("run " + Temp("missing.yaml").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos);
}

TEST(Cli, RunWritesSummaryAndTables) {
  const auto file = Temp("small.yaml");
  Write(file, "kind: point_approach\nmonte_carlo_runs: 3\nseed: 5\n");
  const auto out = Temp("out");
  const Result r = RunCli("run " + file.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["runs"], 3);
  EXPECT_EQ(j["tracking"]["reached_goal"], 3);
  EXPECT_TRUE(std::filesystem::exists(out / "runs.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "frames.csv"));
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left a temporary file";
  }
}

// A short `homing bench edge`: the keys its report has, both trackers on the same frames,
// and homing's tracker on every frame within its ground-truth tolerance.
TEST(Cli, EdgeBenchWritesBothTrackersOnTheSameFrames) {
#ifndef HOMING_HAVE_EDGE_BENCH
  GTEST_SKIP() << "homing bench edge needs the ViSP peer: this build has HOMING_WITH_VISP=OFF";
#endif
  const auto out = Temp("bench_edge");
  const Result r = RunCli("bench edge --frames 24 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(out / "bench.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["frames"], 24);
  for (const char* who : {"ours", "peer"}) {
    for (const char* key : {"ms_per_frame", "err_t_mm_mean", "err_r_deg_mean", "tracked"}) {
      EXPECT_TRUE(j[who].contains(key)) << who << "." << key;
    }
    EXPECT_GT(j[who]["ms_per_frame"].get<double>(), 0.0) << who;
  }
  EXPECT_EQ(j["ours"]["tracked"], 24);
  EXPECT_LT(j["ours"]["err_t_mm_mean"].get<double>(), 1.0);  // 0.06 % of 1.5 m
  EXPECT_NEAR(j["speed_ratio"].get<double>(),
              j["peer"]["ms_per_frame"].get<double>() / j["ours"]["ms_per_frame"].get<double>(), 1e-9);
  // Edges + KLT on the same frames, its cost beside edge-only.
  EXPECT_EQ(j["ours_edge_klt"]["tracked"], 24);
  EXPECT_EQ(j["ours_edge_klt"]["modalities"], "edge+klt");
  EXPECT_NEAR(j["edge_klt_cost_ratio"].get<double>(),
              j["ours_edge_klt"]["ms_per_frame"].get<double>() / j["ours"]["ms_per_frame"].get<double>(), 1e-9);
  EXPECT_TRUE(std::filesystem::exists(out / "models" / "mockup_far.cao"));
  // the mesh-derived models on the same frames, their cost beside the .cao's.
  EXPECT_EQ(j["ours_mesh_only"]["tracked"], 24);
  EXPECT_NEAR(j["mesh_only_cost_ratio"].get<double>(),
              j["ours_mesh_only"]["ms_per_frame"].get<double>() / j["ours"]["ms_per_frame"].get<double>(), 1e-9);
  // The fair peer rows: ViSP at its own defaults and tuned (its settings written so
  // the command reproduces it), homing with the .cao's visibility alone, and their ratios.
  for (const char* who : {"peer_default", "peer_tuned", "ours_cao_only"}) {
    EXPECT_GT(j[who]["ms_per_frame"].get<double>(), 0.0) << who;
    EXPECT_TRUE(j[who].contains("err_t_mm_mean")) << who;
  }
  EXPECT_EQ(j["peer_default"]["settings"]["max_iterations"], 30);
  EXPECT_EQ(j["peer_default"]["settings"]["angle_appear_deg"], 89.0);
  EXPECT_EQ(j["peer_tuned"]["settings"][0]["me_mask_size"], 3);
  EXPECT_EQ(j["ours_cao_only"]["tracked"], 24);  // the .cao's faces alone still track these frames
  EXPECT_NEAR(j["ratios"]["ours_cao_only_vs_peer_tuned"]["speed"].get<double>(),
              j["peer_tuned"]["ms_per_frame"].get<double>() / j["ours_cao_only"]["ms_per_frame"].get<double>(), 1e-9);
  EXPECT_NE(j["reproduce"].get<std::string>().find("--visp-threshold 2000 --visp-mask-size 3 --visp-scanline true"),
            std::string::npos);
  // A setting from the command line reaches the tuned peer.
  const auto swept = Temp("bench_edge_swept");
  const Result r2 = RunCli("bench edge --frames 4 --visp-threshold 500 --visp-mask-size 5 --out " + swept.string());
  ASSERT_EQ(r2.code, 0) << r2.output;
  std::ifstream in2(swept / "bench.json");
  const auto j2 = nlohmann::json::parse(in2);
  EXPECT_EQ(j2["peer_tuned"]["settings"][1]["me_threshold"], 500.0);
  EXPECT_EQ(j2["peer_tuned"]["settings"][1]["me_mask_size"], 5);
}

}  // namespace

namespace {

TEST(Cli, EveryShippedScenarioFileValidates) {
  int count = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(HOMING_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    ++count;
    const Result r = RunCli("validate " + e.path().string());
    EXPECT_EQ(r.code, 0) << r.output;
  }
  EXPECT_GE(count, 1);
}

}  // namespace

namespace {

// Golden data: models/data/ must be what the generator writes today. To regenerate after
// changing the mock-up: build/bin/homing models --out models/data
TEST(Cli, CommittedMockupFilesMatchTheGenerator) {
  const auto out = Temp("models");
  const Result r = RunCli("models --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f :
       {"mockup_1_50.obj", "mockup_1_50.mtl", "mockup_far.cao", "mockup_near.cao", "mockup_detailed.cao",
        "relay_1_50.obj", "relay_1_50.mtl", "relay_far.cao", "relay_near.cao", "relay_detailed.cao",
        "relay_edge_on_1_50.obj", "relay_edge_on_far.cao", "relay_edge_on_near.cao"}) {
    const auto committed = std::filesystem::path(HOMING_SOURCE_DIR) / "models/data" / f;
    ASSERT_TRUE(std::filesystem::is_regular_file(out / f) && std::filesystem::is_regular_file(committed)) << f;
    EXPECT_EQ(homing::testutil::Slurp(out / f), homing::testutil::Slurp(committed))
        << f << " differs: regenerate with `homing models --out models/data`";
  }
}

}  // namespace

// ViSP's template tracker as a rover-kind peer (registered by the app): its rows in
// the same table, on the same targets as homing's configuration; a build without ViSP
// rejects the type by name.
TEST(Cli, RoverRunsTheVispTemplatePeer) {
  const auto scenario = Temp("visp_peer.yaml");
  Write(scenario,
        "kind: rover\nworld: {size_m: 16, rocks: [{x_m: 0, y_m: 0, radii_m: [0.45, 0.65, 0.42], seed: 3}]}\n"
        "motion: {start_distance_m: 4.0, end_distance_m: 3.2, step_fraction: 0.05, skips: [0]}\n"
        "targets: {rock: 0, count: 2}\ntrackers: [{name: flown, warp: scale_roll}]\n"
        "peers: [{name: visp, type: visp_zncc, box_px: 21}]\n");
  const auto out = Temp("visp_peer_out");
  const Result r = RunCli("run " + scenario.string() + " --out " + out.string());
#ifndef HOMING_HAVE_EDGE_BENCH
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("unknown peer 'visp_zncc'"), std::string::npos) << r.output;
  GTEST_SKIP() << "the ViSP peer needs HOMING_WITH_VISP=ON";
#endif
  ASSERT_EQ(r.code, 0) << r.output;  // the flown rows track every target
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["table"].size(), 2u);
  EXPECT_EQ(j["table"][1]["tracker"], "visp");
  EXPECT_EQ(j["table"][1]["peer"], true);
  EXPECT_EQ(j["table"][1]["targets"], 2);
  EXPECT_EQ(j["table"][0]["tracked"], 2);
  EXPECT_GT(j["table"][1]["ms_per_update_mean"].get<double>(), 0.0);
}
