// The sensor model's statistics: shot noise is Poisson (variance = mean in electrons),
// read noise adds its variance, saturation at the full well, 8/16-bit quantisation, and
// the lighting schedule of abrupt changes.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "homing/sim/lighting.hpp"
#include "homing/sim/sensor.hpp"

namespace homing::sim {
namespace {

struct Moments {
  double mean, var;
};
Moments Of(const cv::Mat& m) {
  cv::Scalar mean, sd;
  cv::meanStdDev(m, mean, sd);
  return {mean[0], sd[0] * sd[0]};
}

TEST(Sensor, ShotAndReadNoiseHaveTheirVariances) {
  SensorModel s;
  s.format = PixelFormat::kF32;
  s.gain_dn_per_electron = 1.0;  // DN = electrons
  s.electrons_per_radiance = 1.0;
  s.full_well_electrons = 1e9;
  s.black_level_dn = 1000.0;            // so that no noise is clipped at 0
  for (double mean_e : {5.0, 400.0}) {  // the exact Poisson and its normal limit
    s.read_noise_electrons = 0.0;
    const cv::Mat flat(400, 400, CV_32F, cv::Scalar(mean_e));
    Moments m = Of(ApplySensor(flat, s));
    EXPECT_NEAR(m.mean - 1000.0, mean_e, 4.0 * std::sqrt(mean_e / 160000.0) + 1e-9);
    EXPECT_NEAR(m.var / mean_e, 1.0, 0.02);
    s.read_noise_electrons = 10.0;
    m = Of(ApplySensor(flat, s));
    EXPECT_NEAR(m.var / (mean_e + 100.0), 1.0, 0.02);
  }
}

TEST(Sensor, SaturationAndQuantisation) {
  SensorModel s;
  s.read_noise_electrons = 0.0;
  s.shot_noise = false;
  const cv::Mat bright(10, 10, CV_32F, cv::Scalar(10.0));  // 200000 e- > full well
  const cv::Mat out8 = ApplySensor(bright, s);
  ASSERT_EQ(out8.type(), CV_8U);
  EXPECT_EQ(out8.at<std::uint8_t>(3, 3), 255);
  s.format = PixelFormat::kU16;
  s.gain_dn_per_electron = 1.0;
  const cv::Mat mid(10, 10, CV_32F, cv::Scalar(0.5));  // 10000 e- -> 10000 DN
  const cv::Mat out16 = ApplySensor(mid, s);
  ASSERT_EQ(out16.type(), CV_16U);
  EXPECT_EQ(out16.at<std::uint16_t>(5, 5), 10000);
  EXPECT_EQ(ApplySensor(cv::Mat(10, 10, CV_32F, cv::Scalar(2.0)), s).at<std::uint16_t>(0, 0), 20000);  // full well
}

TEST(Sensor, FramesDifferSeedsRepeat) {
  SensorModel s;
  const cv::Mat flat(64, 64, CV_32F, cv::Scalar(0.2));
  const cv::Mat a = ApplySensor(flat, s);
  EXPECT_EQ(cv::norm(a, ApplySensor(flat, s), cv::NORM_INF), 0.0);
  s.frame_index = 1;
  EXPECT_GT(cv::norm(a, ApplySensor(flat, s), cv::NORM_L1), 0.0);
  s.read_noise_electrons = -1;
  EXPECT_NE(s.Validate().error().ToString().find("read_noise_electrons"), std::string::npos);
}

TEST(Sensor, BlurSpreadsAPointAndKeepsItsFlux) {
  SensorModel s;
  s.format = PixelFormat::kF32;
  s.shot_noise = false;
  s.read_noise_electrons = 0.0;
  s.gain_dn_per_electron = 1.0;
  s.electrons_per_radiance = 1.0;
  s.full_well_electrons = 1e9;
  cv::Mat point(41, 41, CV_32F, cv::Scalar(0));
  point.at<float>(20, 20) = 1000.0f;
  s.defocus_sigma_px = 2.0;
  cv::Mat out = ApplySensor(point, s);
  EXPECT_EQ(point.at<float>(20, 20), 1000.0f);  // the input is not modified
  EXPECT_NEAR(cv::sum(out)[0], 1000.0, 1.0);
  EXPECT_LT(out.at<float>(20, 20), 1000.0f / (2 * 3.1416f * 4.0f) * 1.05f);  // peak of a 2 px Gaussian
  EXPECT_NEAR(out.at<float>(20, 22) / out.at<float>(20, 20), std::exp(-0.5f), 0.05f);
  s.defocus_sigma_px = 0.0;
  s.motion_blur_px = 9.0;  // horizontal streak
  out = ApplySensor(point, s);
  EXPECT_NEAR(cv::sum(out)[0], 1000.0, 1.0);
  EXPECT_GT(out.at<float>(20, 24), 50.0f);
  EXPECT_LT(out.at<float>(24, 20), 1.0f);
}

TEST(LightingSchedule, AbruptChangesAtSeed004Times) {
  LightingSchedule schedule;
  const double times[] = {0, 7, 45, 52, 57, 74, 88};  // seed 004 Fig. 12
  for (int i = 0; i < 7; ++i) {
    Lighting l;
    l.ambient = i % 2 ? 0.01 : 0.2;
    schedule.entries.push_back({times[i], l});
  }
  EXPECT_EQ(schedule.IndexAt(6.99), 0);
  EXPECT_EQ(schedule.IndexAt(7.0), 1);
  EXPECT_EQ(schedule.IndexAt(60.0), 4);
  EXPECT_EQ(schedule.IndexAt(1000.0), 6);
  EXPECT_DOUBLE_EQ(schedule.At(50.0).ambient, 0.2);
  Lighting bad;
  bad.suns.push_back({core::Vec3(0, 0, 2), 1.0, true});
  EXPECT_FALSE(bad.Validate());
}

}  // namespace
}  // namespace homing::sim
