// A stereo rig's extrinsics from the files calibration tools write: OpenCV's stereoCalibrate
// (R, T), a Kalibr camchain (cam1.T_cn_cnm1, and both intrinsics) and a ROS camera_info
// pair (the right projection matrix's Tx with both rectification matrices). Each is
// checked against the rig it was written from; a baseline in millimetres is refused.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core/persistence.hpp>

#include "homing/core/so3.hpp"
#include "homing/core/stereo_extrinsics.hpp"
#include "test_dir.hpp"

namespace homing::core {
namespace {

// The rig: the right camera 12 cm to the left camera's right, turned 1.5 deg.
const Mat3 kR = ExpSO3(Vec3(0.004, -0.026, 0.002));
const Vec3 kT(-0.1198, 0.0011, 0.0017);

TEST(StereoExtrinsics, OpenCvStereoCalibrateFile) {
  const testutil::TestDir dir("extrinsics_opencv");
  cv::Mat R(3, 3, CV_64F), T(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    T.at<double>(r) = kT[r];
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = kR(r, c);
  }
  for (const char* name : {"extrinsics.yml", "extrinsics.xml"}) {
    cv::FileStorage fs((dir / name).string(), cv::FileStorage::WRITE);
    fs << "R" << R << "T" << T << "R1" << R << "P1" << cv::Mat::eye(3, 4, CV_64F);
    fs.release();
    const auto e = ReadStereoExtrinsics(dir / name);
    ASSERT_TRUE(e) << e.error().ToString();
    EXPECT_LT((e->R - kR).norm(), 1e-12);
    EXPECT_LT((e->T_m - kT).norm(), 1e-12);
  }
  cv::FileStorage mm((dir / "mm.yml").string(), cv::FileStorage::WRITE);
  mm << "R" << R << "T" << cv::Mat(1000.0 * T);
  mm.release();
  const auto e = ReadStereoExtrinsics(dir / "mm.yml");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().field, "T");
  EXPECT_NE(e.error().message.find("units?"), std::string::npos) << e.error().ToString();
  std::ofstream(dir / "none.yml") << "%YAML:1.0\nfoo: 1\n";
  EXPECT_FALSE(ReadStereoExtrinsics(dir / "none.yml"));
}

TEST(StereoExtrinsics, KalibrCamchainGivesTheExtrinsicsAndBothCameras) {
  const testutil::TestDir dir("extrinsics_kalibr");
  std::ofstream f(dir / "camchain.yaml");
  f << "cam0:\n  camera_model: pinhole\n  distortion_coeffs: [-0.28, 0.07, 0.0002, 1.8e-05]\n"
       "  distortion_model: radtan\n  intrinsics: [458.6, 457.3, 367.2, 248.4]\n  resolution: [752, 480]\n"
       "cam1:\n  T_cn_cnm1:\n";
  for (int r = 0; r < 3; ++r)
    f << "  - [" << kR(r, 0) << ", " << kR(r, 1) << ", " << kR(r, 2) << ", " << kT[r] << "]\n";
  f << "  - [0.0, 0.0, 0.0, 1.0]\n  camera_model: pinhole\n  distortion_coeffs: [-0.28, 0.07, -0.0001, -5e-05]\n"
       "  distortion_model: radtan\n  intrinsics: [457.6, 456.1, 379.9, 255.2]\n  resolution: [752, 480]\n";
  f.close();
  EXPECT_TRUE(IsKalibrCamchain(dir / "camchain.yaml"));
  const auto e = ReadStereoExtrinsics(dir / "camchain.yaml");
  ASSERT_TRUE(e) << e.error().ToString();
  EXPECT_LT((e->R - kR).norm(), 1e-5);  // the file's printed digits
  EXPECT_LT((e->T_m - kT).norm(), 1e-6);
  const auto cam1 = ReadKalibrCamera(dir / "camchain.yaml", "cam1");
  ASSERT_TRUE(cam1) << cam1.error().ToString();
  EXPECT_EQ(cam1->width_px, 752);
  EXPECT_DOUBLE_EQ(cam1->fx, 457.6);
  EXPECT_DOUBLE_EQ(cam1->cy, 255.2);
  EXPECT_DOUBLE_EQ(cam1->distortion.p1, -0.0001);
  EXPECT_FALSE(ReadKalibrCamera(dir / "camchain.yaml", "cam2"));
  // Brackets nested 100000 deep would overflow yaml-cpp's recursive parser: refused first.
  std::ofstream(dir / "deep.yaml") << "cam0: {intrinsics: " << std::string(100000, '[') << "\n";
  const auto deep = ReadKalibrCamera(dir / "deep.yaml", "cam0");
  ASSERT_FALSE(deep);
  EXPECT_NE(deep.error().message.find("nested deeper than 32"), std::string::npos) << deep.error().ToString();
  EXPECT_FALSE(IsKalibrCamchain(dir / "deep.yaml"));
  EXPECT_FALSE(ReadStereoExtrinsics(dir / "deep.yaml"));  // OpenCV's YAML parser is recursive too
}

// ROS camera_info: p_rect = R_rect p in each camera, and the right's P = [f' 0 c' Tx; ...]
// with Tx = -f' B: the extrinsics are R = R_right^T R_left, T = R_right^T (Tx / f', 0, 0).
TEST(StereoExtrinsics, RosCameraInfoPairGivesTheRigFromItsRectification) {
  const testutil::TestDir dir("extrinsics_ros");
  const Mat3 R_left = ExpSO3(Vec3(0.01, 0.02, -0.003));
  const Vec3 baseline_rect(-0.12, 0.0, 0.0);  // the right camera 12 cm along the rectified x
  const Mat3 R_right = ExpSO3(Vec3(0.011, 0.019, -0.002));
  const double f = 700.0;
  auto write = [&](const char* name, const Mat3& R, double Tx) {
    std::ofstream out(dir / name);
    out << "image_width: 752\nimage_height: 480\ncamera_name: cam\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
           "  data: [700, 0, 376, 0, 700, 240, 0, 0, 1]\ndistortion_model: plumb_bob\ndistortion_coefficients:\n"
           "  rows: 1\n  cols: 5\n  data: [0, 0, 0, 0, 0]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [";
    for (int k = 0; k < 9; ++k) out << R(k / 3, k % 3) << (k < 8 ? ", " : "]\n");
    out << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [700, 0, 376, " << Tx
        << ", 0, 700, 240, 0, 0, 0, 1, 0]\n";
  };
  write("left.yaml", R_left, 0.0);
  write("right.yaml", R_right, f * baseline_rect.x());
  const auto e = ReadStereoExtrinsics(dir / "right.yaml", dir / "left.yaml");
  ASSERT_TRUE(e) << e.error().ToString();
  // A point in the left camera, through both rectified frames, lands where R, T put it.
  const Vec3 p_left(0.3, -0.2, 4.0);
  const Vec3 p_right = R_right.transpose() * (R_left * p_left + baseline_rect);
  EXPECT_LT((e->R * p_left + e->T_m - p_right).norm(), 1e-5);
  EXPECT_NEAR(e->T_m.norm(), 0.12, 1e-5);
  EXPECT_FALSE(ReadStereoExtrinsics(dir / "right.yaml"));  // the pair needs the left file
}

}  // namespace
}  // namespace homing::core
