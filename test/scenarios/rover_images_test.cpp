// A user's own stereo pairs (`kind: rover_images`): a sequence written to disk as a user
// would bring it (8-bit left and 16-bit right PNGs, CAHVOR files in the rover frame, an
// odometry CSV of pose changes), rendered here from the Mars yard with the cameras fixed
// on a rover driving at a rock. The target's 3-D point after the last pair is checked
// against the surface point the designated pixel sees (the simulator's ray cast), with the
// odometry and without it (the search window then finds the target by itself).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>

#include "homing/core/camera_conversion.hpp"
#include "homing/core/camera_io.hpp"
#include "homing/core/placed_camera.hpp"
#include "homing/core/so3.hpp"
#include "homing/scenarios/rover_images.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "homing/scenarios/vo_images.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/rover_world.hpp"
#include "run_report.hpp"
#include "scenario_config.hpp"
#include "test_dir.hpp"

namespace homing::scenarios {
namespace {

// report.md's key numbers of these kinds resolve in their real summary.json (run_report.cpp).
void ExpectKeyNumbers(const std::filesystem::path& summary_file) {
  std::ifstream in(summary_file);
  const auto summary = nlohmann::json::parse(in);
  for (const auto& missing : app::MissingKeyNumbers(summary)) ADD_FAILURE() << summary["kind"] << ": no " << missing;
  EXPECT_GE(app::KeyNumbers(summary).size(), 1u);
}

using core::SE3;
using core::Vec3;

constexpr int kPairs = 5;
constexpr int kRigPairs = 3;

// The world, the cameras on the rover (level at 1.5 m, tilted 15 deg down, B = 20 cm),
// and the truth of the pixel the test designates.
struct Sequence {
  core::Vec2 designated_px;
  Vec3 p_r0 = Vec3::Zero();      // the designated surface point in the first pair's rover frame
  Vec3 p_r_last = Vec3::Zero();  // ... and in the last pair's
  std::vector<SE3> r0Mr;         // the rover at each pair in the first pair's frame
};

SE3 LeftMount() {
  core::Mat3 body_to_camera;
  body_to_camera.col(0) = Vec3(0, -1, 0), body_to_camera.col(1) = Vec3(0, 0, -1), body_to_camera.col(2) = Vec3(1, 0, 0);
  return SE3(core::ExpSO3(Vec3(0, 15.0 * core::kDeg, 0)) * body_to_camera, Vec3(0, 0, 1.5));
}

Vec3 RollPitchYawDeg(const core::Mat3& R) {  // R = Rz(yaw) Ry(pitch) Rx(roll)
  return Vec3(std::atan2(R(2, 1), R(2, 2)), -std::asin(R(2, 0)), std::atan2(R(1, 0), R(0, 0))) / core::kDeg;
}

// The rig: the seed's navcam written as CAHVOR files (B = 20 cm), or any pinhole with
// OpenCV's distortion written as OpenCV YAML files with an OpenCV extrinsics file.
struct Rig {
  core::PinholeCamera pinhole = SeedNavcam();
  double baseline_m = 0.2;
  bool cahvor_files = true;
  static core::PinholeCamera SeedNavcam() {
    core::PinholeCamera c;
    c.width_px = 1024, c.height_px = 768, c.fx = c.fy = 0.006 / 4.65e-6, c.cx = 511.5, c.cy = 383.5;
    return c;
  }
};

void WriteCalibration(const testutil::TestDir& dir, const Rig& rig, const SE3& rMl, const SE3& rMr) {
  if (rig.cahvor_files) {
    const auto left_r = core::PinholeToCahvor(rig.pinhole, rMl), right_r = core::PinholeToCahvor(rig.pinhole, rMr);
    EXPECT_TRUE(core::WriteJplCameraModel(dir / "left.cahvor", *left_r));
    EXPECT_TRUE(core::WriteJplCameraModel(dir / "right.cahvor", *right_r));
    return;
  }
  EXPECT_TRUE(core::WriteOpenCvCalibration(dir / "left.yaml", rig.pinhole));
  EXPECT_TRUE(core::WriteOpenCvCalibration(dir / "right.yaml", rig.pinhole));
  // stereoCalibrate's convention, p_right = R p_left + T: the right camera B along x.
  cv::FileStorage fs((dir / "extrinsics.yml").string(), cv::FileStorage::WRITE);
  fs << "R" << cv::Mat(cv::Mat::eye(3, 3, CV_64F)) << "T" << cv::Mat(cv::Vec3d(-rig.baseline_m, 0.0, 0.0));
  // The same rig as Kalibr writes it (pinhole-radtan: k1 k2 p1 p2), T_cn_cnm1 = [R T; 0 1].
  const auto& c = rig.pinhole;
  std::ofstream k(dir / "camchain.yaml");
  for (const char* cam : {"cam0", "cam1"}) {
    k << cam << ":\n  camera_model: pinhole\n  distortion_model: radtan\n"
      << fmt::format("  distortion_coeffs: [{}, {}, {}, {}]\n  intrinsics: [{}, {}, {}, {}]\n", c.distortion.k1,
                     c.distortion.k2, c.distortion.p1, c.distortion.p2, c.fx, c.fy, c.cx, c.cy)
      << fmt::format("  resolution: [{}, {}]\n", c.width_px, c.height_px);
  }
  k << fmt::format("  T_cn_cnm1:\n  - [1, 0, 0, {}]\n  - [0, 1, 0, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n",
                   -rig.baseline_m);
}

// pairs: the first kPairs of the drive (the rig tests take three: their renders are the
// tests' cost, most of all under the sanitizers).
Sequence WriteSequence(const testutil::TestDir& dir, const Rig& rig = {}, int pairs = kPairs) {
  sim::RoverWorldParams p;
  p.terrain.size_m = 20.0;
  sim::RockPlacement rock;
  rock.rock.radii_m = Vec3(0.45, 0.65, 0.42);
  rock.rock.seed = 3;
  p.rocks = {rock};
  const auto world = sim::RoverWorld::Create(p);
  EXPECT_TRUE(world);
  const SE3 rMl = LeftMount(), rMr = LeftMount() * SE3(core::Mat3::Identity(), Vec3(rig.baseline_m, 0, 0));
  WriteCalibration(dir, rig, rMl, rMr);
  std::filesystem::create_directories(dir / "left");
  std::filesystem::create_directories(dir / "right");
  const sim::Renderer renderer{core::Camera(rig.pinhole)};
  std::ofstream odometry(dir / "odometry.csv");
  odometry << "dx_m,dy_m,dz_m,droll_deg,dpitch_deg,dyaw_deg\n";
  Sequence s;
  SE3 previous;
  Vec3 p_s = Vec3::Zero();
  for (int k = 0; k < pairs; ++k) {
    const SE3 sMr = world->SettledPose(-5.5 + 0.4 * k, 0.05 * k, 0.01 * k);
    s.r0Mr.push_back(k == 0 ? SE3() : s.r0Mr.front() * (world->SettledPose(-5.5, 0, 0).Inverse() * sMr));
    for (int side = 0; side < 2; ++side) {
      sim::SensorModel sensor;
      sensor.electrons_per_radiance = 80000.0;
      sensor.format = side == 0 ? sim::PixelFormat::kU8 : sim::PixelFormat::kU16;
      sensor.frame_index = 2 * k + side;
      const auto out = renderer.Render(world->scene(), sMr * (side == 0 ? rMl : rMr), world->lighting(), sensor);
      cv::imwrite((dir / (side == 0 ? "left" : "right") / fmt::format("{:02d}.png", k)).string(), out.image);
    }
    if (k == 0) {
      const core::PlacedCamera left_s{rig.pinhole, (sMr * rMl).Inverse()};
      s.designated_px = left_s.Project(world->RockCentre(0) - Vec3(0.4, 0.0, 0.0))->pixel;
      const auto ray = left_s.Unproject(s.designated_px);
      const auto hit = world->Intersect(ray->origin, ray->direction);
      EXPECT_TRUE(hit && hit->rock == 0);
      s.p_r0 = sMr.Inverse() * hit->p_s;
      p_s = hit->p_s;
    } else {
      const SE3 d = previous.Inverse() * sMr;
      const Vec3 rpy = RollPitchYawDeg(d.rotation());
      odometry << fmt::format("{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f}\n", d.translation().x(), d.translation().y(),
                              d.translation().z(), rpy.x(), rpy.y(), rpy.z());
    }
    previous = sMr;
  }
  s.p_r_last = previous.Inverse() * p_s;
  return s;
}

constexpr const char* kCahvorFiles = "{left: left.cahvor, right: right.cahvor}";

std::expected<RoverImagesRun, std::string> RunFile(const testutil::TestDir& dir, const Sequence& s,
                                                   const std::string& extra,
                                                   const std::string& calibration = kCahvorFiles) {
  std::ofstream(dir / "s.yaml") << fmt::format(
      "kind: rover_images\nleft: left\nright: right/%02d.png\ncalibration: {}\ndesignation: {{pixel: [{:.3f}, "
      "{:.3f}]}}\n{}",
      calibration, s.designated_px.x(), s.designated_px.y(), extra);
  const auto scenario = LoadScenario(dir / "s.yaml");
  if (!scenario) return std::unexpected(scenario.error().ToString());
  auto run = RunRoverImages(testutil::ConfigOf<RoverImagesConfig>(*scenario));
  if (!run) return std::unexpected(run.error().ToString());
  return std::move(*run);
}

TEST(RoverImages, TracksAUsersStereoPairsWithAndWithoutOdometry) {
  const testutil::TestDir dir("rover_images");
  const Sequence s = WriteSequence(dir);
  for (const std::string odometry : {"odometry: odometry.csv\n", ""}) {
    const auto run = RunFile(dir, s, odometry);
    ASSERT_TRUE(run) << run.error();
    EXPECT_EQ(run->pairs, kPairs);
    ASSERT_EQ(run->tracks.size(), 1u);
    const auto& t = run->tracks[0];
    EXPECT_EQ(t.tracker, "flown");
    ASSERT_TRUE(t.designation_error.empty()) << t.designation_error;
    EXPECT_EQ(t.updates, kPairs - 1);
    EXPECT_EQ(t.found, kPairs - 1) << odometry;
    // Stereo at ~5 m: the designation within 5 cm of the truth.
    EXPECT_LT((t.designated_p_s - s.p_r0).norm(), 0.05);
    // The last update at ~3.5 m. With the odometry the target is in the first pair's
    // frame: within 3 cm of the truth. Without it the rover is taken to stand still, so
    // p_s is where the target is now, in the last pair's frame (the 2-D track holds).
    EXPECT_LT((t.steps.back().update.p_s - (odometry.empty() ? s.p_r_last : s.p_r0)).norm(), 0.03) << odometry;
    const double first_range = t.designated_p_s.norm(), last_range = t.steps.back().update.p_c.norm();
    EXPECT_LT(last_range, first_range - 1.2);  // the rover drove 1.6 m at it
    if (odometry.empty()) continue;
    const testutil::TestDir out("rover_images_out");
    ASSERT_TRUE(WriteRoverImagesOutputs(*run, out.path()));
    for (const char* f : {"summary.json", "stops.csv", "designation.png", "final_flown.png", "subframes_flown.png"})
      EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
    std::ifstream csv(out / "stops.csv");
    std::string header, row;
    std::getline(csv, header), std::getline(csv, row);
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
    EXPECT_NE(header.find("p_s_x"), std::string::npos);
    ExpectKeyNumbers(out / "summary.json");
  }
  // The same pairs through visual odometry (`kind: vo_images`), seeded by wheel odometry
  // that missed 40 % of every step (slip): the trajectory against the truth.
  std::ofstream slipped(dir / "slipped.csv");
  for (int k = 1; k < kPairs; ++k) {
    const SE3 d = s.r0Mr[k - 1].Inverse() * s.r0Mr[k];
    const Vec3 rpy = RollPitchYawDeg(d.rotation()), t = 0.6 * d.translation();
    slipped << fmt::format("{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f}\n", t.x(), t.y(), t.z(), rpy.x(), rpy.y(),
                           rpy.z());
  }
  slipped.close();
  std::ofstream(dir / "vo.yaml") << "kind: vo_images\nleft: left\nright: right/%02d.png\n"
                                    "calibration: {left: left.cahvor, right: right.cahvor}\nodometry: slipped.csv\n";
  const auto vo_scenario = LoadScenario(dir / "vo.yaml");
  ASSERT_TRUE(vo_scenario) << vo_scenario.error().ToString();
  const auto vo = RunVoImages(testutil::ConfigOf<VoImagesConfig>(*vo_scenario));
  ASSERT_TRUE(vo) << vo.error().ToString();
  ASSERT_EQ(vo->steps.size(), static_cast<std::size_t>(kPairs));
  for (int k = 1; k < kPairs; ++k) {
    EXPECT_TRUE(vo->steps[k].update.converged) << k << ": " << tracker::vo::ToString(vo->steps[k].update.failure);
    // Each pose within 1 % of the 0.4 m steps driven so far (seed 000: 2-3 %), the last
    // one far inside the odometry's 0.64 m.
    EXPECT_LT((vo->steps[k].sMr.translation() - s.r0Mr[k].translation()).norm(), 0.004 * k) << k;
  }
  EXPECT_GT((vo->steps.back().sMr_odometry.translation() - s.r0Mr.back().translation()).norm(), 0.6);
  const testutil::TestDir vo_out("vo_images_out");
  ASSERT_TRUE(WriteVoImagesOutputs(*vo, vo_out.path()));
  std::ifstream tum(vo_out / "trajectory.tum");
  std::string line;
  std::getline(tum, line);
  EXPECT_EQ(line[0], '#');
  int tum_rows = 0;
  double t = 0, x = 0, y = 0, z = 0, qx = 0, qy = 0, qz = 0, qw = 0;
  while (tum >> t >> x >> y >> z >> qx >> qy >> qz >> qw) ++tum_rows;
  EXPECT_EQ(tum_rows, kPairs);
  EXPECT_NEAR(t, kPairs - 1, 1e-9);  // the pair index without a timestamps file
  EXPECT_LT((Vec3(x, y, z) - s.r0Mr.back().translation()).norm(), 0.02);
  EXPECT_NEAR(std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw), 1.0, 1e-6);
  for (const char* f : {"summary.json", "trajectory.csv", "odometry.tum"})
    EXPECT_TRUE(std::filesystem::exists(vo_out / f)) << f;
  ExpectKeyNumbers(vo_out / "summary.json");
  // Odometry rows that do not match the pairs, and images of another size than the
  // calibration: errors naming the file.
  std::ofstream(dir / "short.csv") << "0.4,0,0,0,0,0\n";
  const auto rows = RunFile(dir, s, "odometry: short.csv\n");
  ASSERT_FALSE(rows);
  EXPECT_NE(rows.error().find("short.csv: 1 steps of odometry for 5 pairs"), std::string::npos) << rows.error();
  core::PinholeCamera small;
  small.width_px = 640, small.height_px = 480, small.fx = small.fy = 500, small.cx = 319.5, small.cy = 239.5;
  ASSERT_TRUE(core::WriteJplCameraModel(dir / "left.cahvor", *core::PinholeToCahvor(small, LeftMount())));
  ASSERT_TRUE(core::WriteJplCameraModel(dir / "right.cahvor", *core::PinholeToCahvor(small, LeftMount())));
  const auto size = RunFile(dir, s, "");
  ASSERT_FALSE(size);
  EXPECT_NE(size.error().find("00.png: 1024x768 pixels, but the calibration is 640x480"), std::string::npos)
      << size.error();
}

// A rig unlike the seed's navcam: a pinhole with OpenCV's five distortion coefficients,
// f = 1450 px, B = 40 cm (f B = 580 px m), calibrated as OpenCV writes it (two camera
// files and an extrinsics file). The designated rock about 5 m away lies about 110 px of
// disparity away, beyond the seed's 80 px search from infinity: the search spans the rig's
// ranges, and stereo runs through the distorted model itself (nothing converts to CAHVOR).
TEST(RoverImages, ADistortedPinholeRigWithAnExtrinsicsFileDesignatesAndTracksAtNativeResolution) {
  const testutil::TestDir dir("rover_images_pinhole");
  Rig rig;
  rig.cahvor_files = false, rig.baseline_m = 0.4;
  rig.pinhole.width_px = 1280, rig.pinhole.height_px = 960, rig.pinhole.fx = rig.pinhole.fy = 1450.0;
  rig.pinhole.cx = 641.3, rig.pinhole.cy = 478.6;
  rig.pinhole.distortion = core::Distortion{-0.12, 0.05, 4e-4, -3e-4, -0.01};
  const Sequence s = WriteSequence(dir, rig, kRigPairs);
  const std::string calibration =
      "{left: left.yaml, right: right.yaml, extrinsics: extrinsics.yml, mount_tilt_deg: 15}";
  const auto run = RunFile(dir, s, "odometry: odometry.csv\n", calibration);
  ASSERT_TRUE(run) << run.error();
  ASSERT_EQ(run->tracks.size(), 1u);
  const auto& t = run->tracks[0];
  ASSERT_TRUE(t.designation_error.empty()) << t.designation_error;
  EXPECT_EQ(t.found, kRigPairs - 1);
  EXPECT_GT(t.designated_p_s.norm(), 5.0);
  EXPECT_LT((t.designated_p_s - s.p_r0).norm(), 0.03);  // eq. 1 at 5 m: 4.3 cm per px of disparity
  EXPECT_LT((t.steps.back().update.p_s - s.p_r0).norm(), 0.03);
  // A designation the tracker refuses: its reason in summary.json's notes, which the
  // terminal and report.md print.
  const auto strict = RunFile(dir, s, "trackers: [{name: strict, min_stereo_score: 0.999}]\n", calibration);
  ASSERT_TRUE(strict) << strict.error();
  ASSERT_FALSE(strict->tracks[0].designation_error.empty());
  app::RunReport report;
  report.summary = nlohmann::json::parse(RoverImagesSummaryJson(*strict));
  const std::string terminal = app::TerminalSummary(report, app::RunReportInput{});
  EXPECT_NE(terminal.find("strict: not designated: designation: stereo score"), std::string::npos) << terminal;
  // The same file with T in millimetres, and the same mistake inline: "units?", at the field.
  cv::FileStorage mm((dir / "extrinsics_mm.yml").string(), cv::FileStorage::WRITE);
  mm << "R" << cv::Mat(cv::Mat::eye(3, 3, CV_64F)) << "T" << cv::Mat(cv::Vec3d(-400.0, 0.0, 0.0));
  mm.release();
  for (const auto& [cal, field] :
       {std::pair{std::string("{left: left.yaml, right: right.yaml, extrinsics: extrinsics_mm.yml}"),
                  std::string("calibration.extrinsics")},
        std::pair{std::string("{left: left.yaml, right: right.yaml, R: [1, 0, 0, 0, 1, 0, 0, 0, 1], T: [-400, 0, 0]}"),
                  std::string("calibration.T")}}) {
    std::ofstream(dir / "mm.yaml") << "kind: rover_images\nleft: left\nright: right/%02d.png\ncalibration: " << cal
                                   << "\ndesignation: {pixel: [600, 500]}\n";
    const auto checked = CheckScenarioFile(dir / "mm.yaml");
    ASSERT_FALSE(checked) << cal;
    EXPECT_EQ(checked.error().front().field, field);
    EXPECT_GT(checked.error().front().line, 0);
    EXPECT_NE(checked.error().front().message.find("units?"), std::string::npos) << checked.error().front().ToString();
  }
}

// The seed's navcam given as a Kalibr camchain alone (both cameras and the extrinsics).
TEST(RoverImages, AKalibrCamchainIsTheWholeCalibration) {
  const testutil::TestDir dir("rover_images_kalibr");
  Rig rig;
  rig.cahvor_files = false;
  const Sequence s = WriteSequence(dir, rig, kRigPairs);
  const auto run =
      RunFile(dir, s, "odometry: odometry.csv\n",
              "{left: camchain.yaml, right: camchain.yaml, extrinsics: camchain.yaml, mount_tilt_deg: 15}");
  ASSERT_TRUE(run) << run.error();
  const auto& t = run->tracks.at(0);
  ASSERT_TRUE(t.designation_error.empty()) << t.designation_error;
  EXPECT_EQ(t.found, kRigPairs - 1);
  EXPECT_LT((t.designated_p_s - s.p_r0).norm(), 0.05);  // stereo at ~5 m
  EXPECT_LT((t.steps.back().update.p_s - s.p_r0).norm(), 0.03);
}

TEST(RoverImages, BadInputNamesTheFile) {
  const testutil::TestDir dir("rover_images_bad");
  std::filesystem::create_directories(dir / "l");
  std::ofstream(dir / "cam.cahvor") << "not a model\n";
  auto load = [&](const std::string& text) {
    std::ofstream(dir / "s.yaml") << text;
    return LoadScenario(dir / "s.yaml");
  };
  auto missing = load(
      "kind: rover_images\nleft: l\nright: r\ncalibration: {left: nope.cahvor, right: cam.cahvor}\n"
      "designation: {pixel: [1, 2]}\n");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().field, "calibration.left");
  auto pixel = load("kind: rover_images\nleft: l\nright: r\ncalibration: {left: cam.cahvor, right: cam.cahvor}\n");
  ASSERT_FALSE(pixel);
  EXPECT_EQ(pixel.error().field, "designation.pixel");
  auto rotation = load(
      "kind: rover_images\nleft: l\nright: r\ncalibration: {left: cam.cahvor, right: cam.cahvor, R: [1, 0, 0, 0, 2, "
      "0, 0, 0, 1]}\ndesignation: {pixel: [1, 2]}\n");
  ASSERT_FALSE(rotation);
  EXPECT_EQ(rotation.error().field, "calibration.R");
  auto ok = load(
      "kind: rover_images\nleft: l\nright: l\ncalibration: {left: cam.cahvor, right: cam.cahvor}\n"
      "designation: {pixel: [1, 2]}\n");
  ASSERT_TRUE(ok) << ok.error().ToString();
  const auto run = RunRoverImages(testutil::ConfigOf<RoverImagesConfig>(*ok));
  ASSERT_FALSE(run);  // an empty folder
  EXPECT_NE(run.error().ToString().find("no images"), std::string::npos) << run.error().ToString();
}

}  // namespace
}  // namespace homing::scenarios
