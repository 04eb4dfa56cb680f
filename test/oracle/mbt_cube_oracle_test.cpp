// ViSP's real mbt/cube sequence (visp-images-data: 218 frames of a hand-held cube, its
// cube.0.pos start pose): homing's edge-only tracker follows every frame, and agrees with
// ViSP's vpMbGenericTracker in EDGE+KLT mode, run in the same test as the oracle, within
// 3 px RMS over the cube's 8 projected vertices on every frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "homing/core/pose_io.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/models/face_mesh.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/tracker/edge/edge_tracker.hpp"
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

TEST(MbtCubeOracle, EdgeOnlyTrackerAgreesWithViSPEdgeKltOnEveryFrame) {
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

  tracker::edge::EdgeTrackerConfig config;
  tracker::edge::ModelLevel level{"cube", *model, 0.0, 1e9, {}, {}, {}};
  level.params.sample_step_px = 4.0;  // cube.xml's vpMe settings: step 4, range 7
  level.params.search_range_px = 7;
  level.params.max_iterations = 30;
  config.levels = {level};
  auto ours = tracker::edge::EdgeTracker::Create(config, camera, &*scene);
  ASSERT_TRUE(ours) << ours.error();

  const auto start = core::ReadPoseFile(kMbt / "cube.0.pos");
  ASSERT_TRUE(start) << start.error().ToString();
  ours->Initialize(*start);
  ASSERT_TRUE(visp.Initialize(first.data, first.cols, first.rows, static_cast<int>(first.step), start->Matrix()))
      << visp.error();

  int frames = 0, tracked = 0;
  double worst_rms = 0.0, sum_rms = 0.0;
  for (int k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "image%04d.pgm", k);
    const cv::Mat image = cv::imread((kMbt / "cube" / name).string(), cv::IMREAD_GRAYSCALE);
    if (image.empty()) break;
    ++frames;
    ASSERT_TRUE(visp.Track(image.data, image.cols, image.rows, static_cast<int>(image.step))) << visp.error();
    const auto r = ours->Track(image);
    tracked += r.target_found;
    const core::SE3 oracle = PoseOf(visp.pose());
    double ss = 0.0;
    for (const core::Vec3& X : model->points) {
      const auto a = camera.ProjectPoint(r.cMo * X);
      const auto b = camera.ProjectPoint(oracle * X);
      ASSERT_TRUE(a && b) << "frame " << k;
      ss += (*a - *b).squaredNorm();
    }
    const double rms = std::sqrt(ss / model->points.size());
    EXPECT_LT(rms, 3.0) << "frame " << k;
    worst_rms = std::max(worst_rms, rms);
    sum_rms += rms;
  }
  std::printf("cube: %d frames, %d tracked; vertex RMS vs ViSP EDGE+KLT: mean %.2f px, max %.2f px\n", frames, tracked,
              sum_rms / std::max(1, frames), worst_rms);
  EXPECT_EQ(frames, 218);
  EXPECT_EQ(tracked, frames);
}

}  // namespace
}  // namespace homing
