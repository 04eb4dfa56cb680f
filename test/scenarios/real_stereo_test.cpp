// Real stereo images: OpenCV's stereo sample set (test/data/opencv_stereo: 13 pairs of
// 640x480 greyscale JPEGs from a static rig, a 9x6 chessboard of 25 mm squares moved in front
// of an office), with the calibration OpenCV's own calibrateCamera and stereoCalibrate make
// of it (five distortion coefficients per camera, an extrinsics file), as a user would give
// it. `rover_images` designates a point on the static keyboard at native resolution and
// tracks it through the other pairs: the rig and the keyboard never move, so the truth is the
// designated pixel itself, and the peers on the same pixels in the same run are OpenCV's SGBM
// (the designation's range) and cv::matchTemplate (the track).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "homing/scenarios/rover_images.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "scenario_config.hpp"
#include "test_dir.hpp"

namespace homing::scenarios {
namespace {

const std::filesystem::path kRealData = std::filesystem::path(HOMING_SOURCE_DIR) / "test/data/opencv_stereo";
const core::Vec2 kKeyboardPx(118.0, 405.0);  // a key on the keyboard, left image, every pair
constexpr double kSquareM = 0.025;           // OpenCV's left_intrinsics.yml: square_size

std::vector<std::filesystem::path> RealImages(const char* side) {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(kRealData / side)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// OpenCV's calibration of the rig from its own chessboard images: each camera by
// calibrateCamera (k1 k2 p1 p2 k3), then R, T by stereoCalibrate with the intrinsics fixed.
struct OpenCvRig {
  cv::Mat K[2], D[2], R, T;
  double rms_px = 0.0;
};
OpenCvRig CalibrateOpenCvRig() {
  const cv::Size board(9, 6);
  std::vector<cv::Point3f> square_corners;
  for (int r = 0; r < board.height; ++r)
    for (int c = 0; c < board.width; ++c) square_corners.emplace_back(float(c * kSquareM), float(r * kSquareM), 0.f);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image[2];
  const auto left = RealImages("left"), right = RealImages("right");
  for (std::size_t k = 0; k < left.size(); ++k) {
    std::vector<cv::Point2f> corners[2];
    bool found = true;
    for (int s = 0; s < 2; ++s) {
      const cv::Mat grey = cv::imread((s == 0 ? left : right)[k].string(), cv::IMREAD_GRAYSCALE);
      found = found && cv::findChessboardCorners(grey, board, corners[s],
                                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (found)
        cv::cornerSubPix(grey, corners[s], cv::Size(11, 11), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
    }
    if (!found) continue;
    object.push_back(square_corners), image[0].push_back(corners[0]), image[1].push_back(corners[1]);
  }
  OpenCvRig rig;
  for (int s = 0; s < 2; ++s) {
    std::vector<cv::Mat> rvecs, tvecs;
    cv::calibrateCamera(object, image[s], cv::Size(640, 480), rig.K[s], rig.D[s], rvecs, tvecs);
  }
  cv::Mat E, F;
  rig.rms_px = cv::stereoCalibrate(object, image[0], image[1], rig.K[0], rig.D[0], rig.K[1], rig.D[1],
                                   cv::Size(640, 480), rig.R, rig.T, E, F, cv::CALIB_FIX_INTRINSIC);
  return rig;
}

// The files as OpenCV's calibration samples write them.
void WriteOpenCvRig(const OpenCvRig& rig, const std::filesystem::path& dir) {
  for (int s = 0; s < 2; ++s) {
    cv::FileStorage fs((dir / (s == 0 ? "left.yml" : "right.yml")).string(), cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480 << "camera_matrix" << rig.K[s] << "distortion_coefficients"
       << rig.D[s];
  }
  cv::FileStorage fs((dir / "extrinsics.yml").string(), cv::FileStorage::WRITE);
  fs << "R" << rig.R << "T" << rig.T << "rms_px" << rig.rms_px;
}

// The shipped calibration is what OpenCV makes of the shipped images (HOMING_WRITE_TEST_DATA=1
// writes it anew).
TEST(RealStereo, TheShippedCalibrationIsOpenCvsOwnOfTheShippedImages) {
  const OpenCvRig rig = CalibrateOpenCvRig();
  if (std::getenv("HOMING_WRITE_TEST_DATA") != nullptr) WriteOpenCvRig(rig, kRealData);
  EXPECT_LT(rig.rms_px, 0.5);
  cv::FileStorage fs((kRealData / "extrinsics.yml").string(), cv::FileStorage::READ);
  cv::Mat T;
  fs["T"] >> T;
  ASSERT_FALSE(T.empty());
  EXPECT_LT(cv::norm(T - rig.T), 1e-4);  // 0.1 mm
  EXPECT_GT(cv::norm(T), 0.01);          // metres, as 25 mm squares make it
}

// SGBM on the rectified pair: the designated pixel's range in the left camera (the peer's).
double SgbmRangeM(const OpenCvRig& rig, const cv::Mat& left, const cv::Mat& right, const core::Vec2& px) {
  cv::Mat R1, R2, P1, P2, Q, maps[4], rect[2], disparity;
  cv::stereoRectify(rig.K[0], rig.D[0], rig.K[1], rig.D[1], left.size(), rig.R, rig.T, R1, R2, P1, P2, Q,
                    cv::CALIB_ZERO_DISPARITY, 0);
  cv::initUndistortRectifyMap(rig.K[0], rig.D[0], R1, P1, left.size(), CV_32FC1, maps[0], maps[1]);
  cv::initUndistortRectifyMap(rig.K[1], rig.D[1], R2, P2, left.size(), CV_32FC1, maps[2], maps[3]);
  cv::remap(left, rect[0], maps[0], maps[1], cv::INTER_LINEAR);
  cv::remap(right, rect[1], maps[2], maps[3], cv::INTER_LINEAR);
  const auto sgbm = cv::StereoSGBM::create(32, 64, 7, 8 * 49, 32 * 49, 1, 0, 10, 100, 2);  // 32-96 px: 0.5-1.4 m
  sgbm->compute(rect[0], rect[1], disparity);
  std::vector<cv::Point2f> in{cv::Point2f(float(px.x()), float(px.y()))}, out;
  cv::undistortPoints(in, out, rig.K[0], rig.D[0], R1, P1);
  const double d = disparity.at<short>(cvRound(out[0].y), cvRound(out[0].x)) / 16.0;
  if (!(d > 0)) return -1.0;
  cv::Mat p = Q * (cv::Mat_<double>(4, 1) << out[0].x, out[0].y, d, 1.0);
  const cv::Vec3d rect_point(p.at<double>(0) / p.at<double>(3), p.at<double>(1) / p.at<double>(3),
                             p.at<double>(2) / p.at<double>(3));
  return cv::norm(rect_point);  // a rotation (R1) keeps the range
}

// Pairs 2-13 of the set at 40 % of their brightness (a darker exposure), as 8-bit PNGs.
void WriteDarker(const std::filesystem::path& out) {
  for (const char* side : {"left", "right"}) {
    std::filesystem::create_directories(out / side);
    const auto files = RealImages(side);
    for (std::size_t k = 0; k < files.size(); ++k) {
      cv::Mat image = cv::imread(files[k].string(), cv::IMREAD_GRAYSCALE), dark;
      image.convertTo(dark, CV_8U, k == 0 ? 1.0 : 0.4);
      cv::imwrite((out / side / fmt::format("{:02d}.png", k)).string(), dark);
    }
  }
}

OpenCvRig ShippedRig() {
  OpenCvRig rig;
  for (int s = 0; s < 2; ++s) {
    cv::FileStorage fs((kRealData / (s == 0 ? "left.yml" : "right.yml")).string(), cv::FileStorage::READ);
    fs["camera_matrix"] >> rig.K[s], fs["distortion_coefficients"] >> rig.D[s];
  }
  cv::FileStorage ext((kRealData / "extrinsics.yml").string(), cv::FileStorage::READ);
  ext["R"] >> rig.R, ext["T"] >> rig.T;
  return rig;
}

// matchTemplate of `first`'s 21 px template at px in `image`, within 20 px: the peak, its score.
std::pair<core::Vec2, double> MatchTemplatePeer(const cv::Mat& image, const cv::Mat& first, const core::Vec2& px) {
  const cv::Rect box(int(std::lround(px.x())) - 10, int(std::lround(px.y())) - 10, 21, 21);
  const cv::Rect window = cv::Rect(box.x - 20, box.y - 20, 61, 61) & cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat result;
  cv::matchTemplate(image(window), first(box), result, cv::TM_CCOEFF_NORMED);
  double best = 0;
  cv::Point peak;
  cv::minMaxLoc(result, nullptr, &best, nullptr, &peak);
  return {core::Vec2(window.x + peak.x + 10, window.y + peak.y + 10), best};
}

std::expected<RoverImagesRun, std::string> RunOn(const testutil::TestDir& dir, const std::filesystem::path& images) {
  std::ofstream(dir / "s.yaml") << fmt::format(
      "kind: rover_images\nleft: {0}/left\nright: {0}/right\n"
      "calibration: {{left: {1}/left.yml, right: {1}/right.yml, extrinsics: {1}/extrinsics.yml}}\n"
      "designation: {{pixel: [{2}, {3}], min_range_m: 0.3, max_range_m: 10}}\n",
      images.string(), kRealData.string(), kKeyboardPx.x(), kKeyboardPx.y());
  const auto scenario = CheckScenarioFile(dir / "s.yaml");
  if (!scenario) return std::unexpected(scenario.error().front().ToString());
  auto run = RunRoverImages(testutil::ConfigOf<RoverImagesConfig>(scenario->scenario));
  if (!run) return std::unexpected(run.error().ToString());
  return std::move(*run);
}

TEST(RealStereo, DesignatesAndTracksAPointAtNativeResolutionAgainstSgbmAndMatchTemplate) {
  const testutil::TestDir dir("real_stereo");
  WriteDarker(dir / "dark");
  const OpenCvRig rig = ShippedRig();
  const auto left = RealImages("left"), right = RealImages("right");
  const cv::Mat l0 = cv::imread(left[0].string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat r0 = cv::imread(right[0].string(), cv::IMREAD_GRAYSCALE);
  const double sgbm_m = SgbmRangeM(rig, l0, r0, kKeyboardPx);  // the peer's range of the designated pixel
  ASSERT_GT(sgbm_m, 0.0);
  for (const auto& images : {kRealData, dir / "dark"}) {
    const auto run = RunOn(dir, images);
    ASSERT_TRUE(run) << run.error();
    ASSERT_EQ(run->pairs, 13);
    const auto& t = run->tracks.at(0);
    ASSERT_TRUE(t.designation_error.empty()) << t.designation_error;
    ASSERT_EQ(t.updates, 12) << images;
    const double range_m = t.steps.front().update.p_c.norm();
    const double one_px_m = range_m * range_m / (rig.K[0].at<double>(0, 0) * cv::norm(rig.T));  // eq. 1, 1 px
    EXPECT_NEAR(range_m, sgbm_m, one_px_m) << "SGBM " << sgbm_m << " m";
    // The peer in every later image, left and right: where the board hides the point from
    // the right camera (the right peer's score drops), the target must not be NORMAL.
    const core::Vec2 right_px = t.steps.front().update.right_px;
    int normal_and_off = 0, hidden = 0, found = 0;
    for (const auto& s : t.steps) {
      const std::size_t k = static_cast<std::size_t>(s.pair);
      const auto [left_peer, left_score] =
          MatchTemplatePeer(cv::imread(left[k].string(), cv::IMREAD_GRAYSCALE), l0, kKeyboardPx);
      const auto [right_peer, right_score] =
          MatchTemplatePeer(cv::imread(right[k].string(), cv::IMREAD_GRAYSCALE), r0, right_px);
      EXPECT_LT((left_peer - kKeyboardPx).norm(), 1.0) << s.pair;
      EXPECT_LT((s.update.left_px - kKeyboardPx).norm(), 1.0) << images << " " << s.pair;  // nothing moved
      if (right_score < 0.7) {
        ++hidden;
        EXPECT_NE(s.update.status.state, core::TrackerState::kNormal) << s.pair;
        EXPECT_FALSE(s.update.loss.empty()) << s.pair;
      } else if (right_score > 0.9) {
        EXPECT_TRUE(s.update.target_found) << images << " " << s.pair << ": " << s.update.loss;
        EXPECT_LT((s.update.right_px - right_peer).norm(), 1.0) << s.pair;
        EXPECT_NEAR(s.update.p_c.norm(), range_m, one_px_m) << s.pair;
      }
      found += s.update.target_found;
      normal_and_off +=
          s.update.status.state == core::TrackerState::kNormal && (s.update.left_px - kKeyboardPx).norm() > 5.0;
    }
    EXPECT_GE(hidden, 1);  // the set has pairs where the board hides the point from the right camera
    EXPECT_GE(found, 8) << images;
    EXPECT_EQ(normal_and_off, 0);  // the false-match metric: NORMAL while more than 5 px off
  }
}

}  // namespace
}  // namespace homing::scenarios
