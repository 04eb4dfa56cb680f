// The `sequence` kind end to end, as a user runs it on lab footage: frames on disk (PNG),
// an OpenCV calibration file, a .cao model, a 4x4 initial pose and a ground-truth CSV,
// here written from a render of a cube whose pose is known exactly; and the bad inputs a
// user makes (missing files, a target behind the camera) reported with file and field.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "homing/core/camera_io.hpp"
#include "homing/core/look_at.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/models/satellite.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "homing/scenarios/sequence.hpp"
#include "homing/sim/renderer.hpp"
#include "scenario_config.hpp"

#include "test_dir.hpp"
#include "text_file.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec3;

core::PinholeCamera Camera() {
  core::PinholeCamera c;
  c.width_px = 640, c.height_px = 480;
  c.fx = c.fy = 600.0, c.cx = 320.0, c.cy = 240.0;
  c.distortion.k1 = -0.08;
  return c;
}

std::string MatrixText(const SE3& T) {
  const core::Mat4 M = T.Matrix();
  std::string s;
  for (int r = 0; r < 4; ++r) s += fmt::format("{:.12f} {:.12f} {:.12f} {:.12f}\n", M(r, 0), M(r, 1), M(r, 2), M(r, 3));
  return s;
}

// A 0.084 m cube (ViSP's mbt/cube size) turning and approaching, 20 frames, with its
// truth: returns the scenario file.
std::filesystem::path WriteCubeSequence(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "frames");
  auto scene = models::RayScene::Create();
  EXPECT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(models::BuildCubeMesh(0.084)), SE3()));
  scene->Commit();
  sim::RenderOptions opt;
  // 3 x 3 multi-jittered samples: at 2 x 2 the coverage noise at edge pixels (sd up to
  // 1/8 px) rather than the tracker sets this short sequence's error.
  opt.supersampling = 3;
  const sim::Renderer renderer(Camera(), opt);
  sim::Lighting light;
  light.ambient = 0.1;
  light.suns.push_back({Vec3(0.5, -0.3, 0.8).normalized(), 1.0, true});
  std::string csv = "frame,tx,ty,tz,tux,tuy,tuz\n";
  for (int k = 0; k < 20; ++k) {
    const double a = 0.02 * k;
    const Vec3 eye(0.18 * std::cos(0.6 + a), -0.14, 0.30 - 0.003 * k);
    const SE3 cMo = core::LookAt(eye + Vec3(0.042, 0.042, 0.042), Vec3(0.042, 0.042, 0.042), Vec3(0, 1, 0)).Inverse();
    sim::SensorModel sensor;
    sensor.frame_index = static_cast<std::uint64_t>(k);
    const auto out = renderer.Render(*scene, cMo.Inverse(), light, sensor);
    cv::imwrite((dir / "frames" / fmt::format("f{:03d}.png", k)).string(), out.image);
    const Vec3 t = cMo.translation(), tu = cMo.ThetaU();
    csv += fmt::format("{},{:.12f},{:.12f},{:.12f},{:.12f},{:.12f},{:.12f}\n", k, t.x(), t.y(), t.z(), tu.x(), tu.y(),
                       tu.z());
    if (k == 0) std::ofstream(dir / "start.txt") << MatrixText(cMo);
  }
  std::ofstream(dir / "truth.csv") << csv;
  models::LineModel cube;
  for (int i = 0; i < 8; ++i) cube.points.emplace_back(i & 1 ? 0.084 : 0, i & 2 ? 0.084 : 0, i & 4 ? 0.084 : 0);
  const int faces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  for (const auto& f : faces) cube.faces.push_back({{f[0], f[1], f[2], f[3]}, "", {}});
  EXPECT_TRUE(models::WriteCao(dir / "cube.cao", cube));
  EXPECT_TRUE(core::WriteOpenCvCalibration(dir / "camera.yaml", Camera()));
  const auto file = dir / "sequence.yaml";
  std::ofstream(file) << "kind: sequence\nname: cube\nimages: frames\ncamera: camera.yaml\n"
                         "models:\n  - {cao: cube.cao, sample_step_px: 4, search_range_px: 7, max_iterations: 30}\n"
                         "initial_pose: start.txt\nground_truth: truth.csv\nrate_hz: 30\n";
  return file;
}

TEST(Sequence, TracksFramesOnDiskAgainstTheirGroundTruth) {
  const testutil::TestDir dir("sequence");
  const auto file = WriteCubeSequence(dir.path());
  auto loaded = LoadScenario(file);
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  const auto run = RunSequence(testutil::ConfigOf<SequenceConfig>(*loaded));
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->frames.size(), 20u);
  EXPECT_TRUE(run->has_ground_truth);
  const auto j = nlohmann::json::parse(SequenceSummaryJson(*run));
  std::printf("%s\n", j["error"].dump().c_str());
  EXPECT_EQ(j["tracked_frames"], 20);
  for (const char* axis : {"x_pct", "y_pct", "z_pct"}) EXPECT_LT(j["error"][axis]["max"].get<double>(), 0.06) << axis;
  for (const char* axis : {"rot_x_deg", "rot_y_deg", "rot_z_deg"})
    EXPECT_LT(j["error"][axis]["max"].get<double>(), 0.1) << axis;
  ASSERT_TRUE(WriteSequenceOutputs(*run, dir / "out"));
  std::ifstream csv(dir / "out" / "frames.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("err_z_pct"), std::string::npos);
}

// The files a scenario names are opened once, by the check, and the run receives them: with
// the camera, the .cao and the start pose gone from the disk after the check, the checked
// scenario still runs to the same result as one read at run time.
TEST(Sequence, TheRunUsesTheFilesTheCheckOpened) {
  const testutil::TestDir dir("sequence_opened");
  const auto file = WriteCubeSequence(dir.path());
  auto checked = CheckScenarioFile(file);
  ASSERT_TRUE(checked) << checked.error().front().ToString();
  const auto unchecked = LoadScenario(file);  // parsed only: its files are read at run time
  ASSERT_TRUE(unchecked) << unchecked.error().ToString();
  const auto reference = RunSequence(testutil::ConfigOf<SequenceConfig>(*unchecked));
  ASSERT_TRUE(reference) << reference.error().ToString();
  for (const char* f : {"camera.yaml", "cube.cao", "start.txt"}) std::filesystem::remove(dir / f);
  EXPECT_FALSE(RunSequence(testutil::ConfigOf<SequenceConfig>(*unchecked)));  // gone from the disk
  const auto run = RunSequence(*checked->scenario.As<SequenceConfig>());
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->frames.size(), reference->frames.size());
  for (std::size_t k = 0; k < run->frames.size(); ++k) {
    EXPECT_EQ(run->frames[k].estimate.pose.Matrix(), reference->frames[k].estimate.pose.Matrix()) << k;
  }
}

TEST(Sequence, BadInputNamesTheFileAndField) {
  const testutil::TestDir dir("sequence");
  const auto file = WriteCubeSequence(dir.path());
  auto rewrite = [&](const std::string& from, const std::string& to) {
    std::string text = testutil::Slurp(file);
    text.replace(text.find(from), from.size(), to);
    std::ofstream(file) << text;
  };
  rewrite("camera: camera.yaml", "camera: nowhere.yaml");
  auto loaded = LoadScenario(file);
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error().field, "camera");
  EXPECT_NE(loaded.error().message.find("nowhere.yaml"), std::string::npos);
  rewrite("camera: nowhere.yaml", "camera: camera.yaml");
  // A target behind the camera: a clear error, not garbage.
  std::ofstream(dir / "start.txt") << "1 0 0 0\n0 1 0 0\n0 0 1 -0.5\n0 0 0 1\n";
  loaded = LoadScenario(file);
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  const auto run = RunSequence(testutil::ConfigOf<SequenceConfig>(*loaded));
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().kind, core::ErrorKind::kBadInput);
  EXPECT_NE(run.error().message().find("behind the camera"), std::string::npos) << run.error().ToString();
  // A pose file that is not a pose.
  std::ofstream(dir / "start.txt") << "1 2 three\n";
  const auto bad = RunSequence(testutil::ConfigOf<SequenceConfig>(*loaded));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().kind, core::ErrorKind::kBadInput);
  EXPECT_NE(bad.error().ToString().find("start.txt:1:5"), std::string::npos) << bad.error().ToString();
}

}  // namespace
}  // namespace homing::scenarios
