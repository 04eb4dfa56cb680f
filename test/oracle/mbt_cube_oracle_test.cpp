// ViSP's real mbt/cube sequence (visp-images-data: 218 frames of a hand-held cube, its
// cube.0.pos start pose): homing's tracker with edges, KLT points and both, against ViSP's
// vpMbGenericTracker in EDGE+KLT mode run in the same test as the oracle (an agreement, not
// ground truth). Edges alone and the hybrid with ViSP's anchored points follow every frame
// within 3 px RMS over the cube's 8 projected vertices; KLT alone and the default hybrid
// (points re-projected every frame) are reported.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <vector>

#include "homing/core/pose_io.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/models/face_mesh.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/tracker/model_tracker.hpp"
#include "homing/visp/mb_tracker.hpp"

namespace homing {
namespace {

const std::filesystem::path kMbt = std::filesystem::path(VISP_IMAGES_DIR) / "mbt";

core::SE3 PoseOf(const Eigen::Matrix4d& M) { return core::SE3(M.topLeftCorner<3, 3>(), M.topRightCorner<3, 1>()); }

TEST(MbtCubeOracle, PosFileReadsAsViSPReadsIt) {
  const auto ours = core::ReadPoseFile(kMbt / "cube.0.pos");
  ASSERT_TRUE(ours) << ours.error().ToString();
  Eigen::Matrix4d visp;
  std::string error;
  ASSERT_TRUE(visp::VispReadPosFile((kMbt / "cube.0.pos").string(), &visp, &error)) << error;
  EXPECT_LT((ours->Matrix() - visp).norm(), 1e-12);
}

// One of homing's configurations on the cube, scored against the oracle frame by frame.
struct CubeRun {
  const char* name;
  std::vector<std::string> modalities;
  bool anchored = false;  // KLT points keep their detection-time model point (not the default)
  std::optional<tracker::ModelTracker> tracker{};
  int tracked = 0;
  double worst_rms = 0.0, sum_rms = 0.0;
  std::vector<double> rms{};
};

// RMS distance (px) between the cube's 8 vertices projected at two poses.
double VertexRms(const core::Camera& camera, const models::LineModel& model, const core::SE3& a, const core::SE3& b) {
  double ss = 0.0;
  for (const core::Vec3& X : model.points) {
    const auto pa = camera.ProjectPoint(a * X), pb = camera.ProjectPoint(b * X);
    if (!pa || !pb) return std::numeric_limits<double>::infinity();
    ss += (*pa - *pb).squaredNorm();
  }
  return std::sqrt(ss / model.points.size());
}

TEST(MbtCubeOracle, EdgeAndHybridTrackersAgreeWithViSPEdgeKltOnEveryFrame) {
  if (!std::filesystem::exists(kMbt / "cube" / "image0000.pgm")) GTEST_SKIP() << "visp-images-data not installed";
  visp::VispMbTracker visp;
  ASSERT_TRUE(visp.ConfigureFromXml(true, true, (kMbt / "cube.xml").string(), (kMbt / "cube.cao").string()))
      << visp.error();
  const visp::VispPinhole vc = visp.camera();
  auto model = models::ReadCao(kMbt / "cube.cao");
  ASSERT_TRUE(model) << model.error().ToString();
  auto scene = models::RayScene::Create();
  ASSERT_TRUE(scene);
  ASSERT_TRUE(
      scene->AddObject(std::make_shared<const models::TriangleMesh>(models::MeshFromFaces(*model)), core::SE3()));
  scene->Commit();
  const cv::Mat first = cv::imread((kMbt / "cube" / "image0000.pgm").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(first.empty());
  core::PinholeCamera camera;
  camera.width_px = first.cols;
  camera.height_px = first.rows;
  camera.fx = vc.px, camera.fy = vc.py, camera.cx = vc.u0, camera.cy = vc.v0;
  const auto start = core::ReadPoseFile(kMbt / "cube.0.pos");
  ASSERT_TRUE(start) << start.error().ToString();

  CubeRun runs[] = {{.name = "edge", .modalities = {"edge"}},
                    {.name = "klt", .modalities = {"klt"}},
                    {.name = "edge+klt", .modalities = {"edge", "klt"}},
                    {.name = "edge+klt anchored (ViSP's design)", .modalities = {"edge", "klt"}, .anchored = true}};
  for (CubeRun& run : runs) {
    tracker::ModelTrackerConfig config;
    tracker::ModelLevel level{"cube", *model, 0.0, 1e9, {}, run.modalities};
    level.params.sample_step_px = 4.0;  // cube.xml's vpMe settings: step 4, range 7
    level.params.search_range_px = 7;
    level.params.max_iterations = 30;
    if (run.anchored) config.modality_options["klt"]["reproject_every_frame"] = 0;
    config.levels = {level};
    auto t = tracker::ModelTracker::Create(config, camera, &*scene);
    ASSERT_TRUE(t) << t.error();
    t->Initialize(*start);
    run.tracker.emplace(std::move(*t));
  }
  ASSERT_TRUE(visp.Initialize(first.data, first.cols, first.rows, static_cast<int>(first.step), start->Matrix()))
      << visp.error();
  int frames = 0;
  for (int k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "image%04d.pgm", k);
    const cv::Mat image = cv::imread((kMbt / "cube" / name).string(), cv::IMREAD_GRAYSCALE);
    if (image.empty()) break;
    ++frames;
    ASSERT_TRUE(visp.Track(image.data, image.cols, image.rows, static_cast<int>(image.step))) << visp.error();
    const core::SE3 oracle = PoseOf(visp.pose());
    for (CubeRun& run : runs) {
      const auto r = run.tracker->Track(image);
      run.tracked += r.target_found;
      run.rms.push_back(VertexRms(camera, *model, r.cMo, oracle));
      run.worst_rms = std::max(run.worst_rms, run.rms.back());
      run.sum_rms += run.rms.back();
    }
  }
  for (const CubeRun& run : runs) {
    std::printf("cube, %s: %d frames, %d tracked; vertex RMS vs ViSP EDGE+KLT: mean %.2f px, max %.2f px\n", run.name,
                frames, run.tracked, run.sum_rms / std::max(1, frames), run.worst_rms);
  }
  EXPECT_EQ(frames, 218);
  // Edges, alone or with KLT points, on every frame within 3 px of the oracle (docs/results/rendezvous.md).
  // Edges alone and the anchored hybrid (ViSP's own design) on every frame within 3 px of
  // ViSP's EDGE+KLT, the hybrid closer than edges alone; the default hybrid (points
  // re-projected every frame, better against ground truth on the nominal approach)
  // tracks every frame too (docs/results/rendezvous.md: its agreement with ViSP is reported, not asserted).
  for (const CubeRun* run : {&runs[0], &runs[3]}) {
    for (int k = 0; k < frames; ++k) EXPECT_LT(run->rms[k], 3.0) << run->name << " frame " << k;
  }
  for (const CubeRun* run : {&runs[0], &runs[2], &runs[3]}) EXPECT_EQ(run->tracked, frames) << run->name;
  EXPECT_LT(runs[3].sum_rms, runs[0].sum_rms);
}

}  // namespace
}  // namespace homing
