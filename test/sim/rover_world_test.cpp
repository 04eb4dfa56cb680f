// The rover world against its own definitions: the terrain mesh against the height
// function it samples, the settled body against the slope, the rocks where they were
// placed, and the regolith texture's prefilter (a far view keeps the near view's mean
// brightness, with less contrast, instead of aliasing).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "homing/core/look_at.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/rover_world.hpp"

namespace homing::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

RoverWorldParams Params(models::TerrainType type) {
  RoverWorldParams p;
  p.terrain.type = type;
  p.terrain.size_m = 16.0;
  p.rocks.push_back(RockPlacement{});
  p.rocks.back().x_m = 3.0;
  return p;
}

TEST(RoverWorld, TerrainMeshFollowsItsHeightFunction) {
  auto world = RoverWorld::Create(Params(models::TerrainType::kShallowIncline));
  ASSERT_TRUE(world) << world.error();
  double worst = 0.0;
  for (double x = -6.0; x <= 6.0; x += 0.37) {
    for (double y = -6.0; y <= 6.0; y += 0.41) {
      if (std::hypot(x - 3.0, y) < 1.0) continue;  // the rock
      const auto hit = world->Intersect(core::Vec3(x, y, 10.0), core::Vec3(0, 0, -1));
      ASSERT_TRUE(hit);
      EXPECT_EQ(hit->rock, -1);
      worst = std::max(worst, std::abs(hit->p_s.z() - world->GroundHeight(x, y)));
    }
  }
  EXPECT_LT(worst, 2e-3);  // linear facets of 10 cm over 0.5 m+ undulations
  const auto rock = world->Intersect(core::Vec3(3.0, 0.0, 10.0), core::Vec3(0, 0, -1));
  ASSERT_TRUE(rock);
  EXPECT_EQ(rock->rock, 0);
  EXPECT_GT(rock->p_s.z(), world->GroundHeight(3.0, 0.0) + 0.1);
}

TEST(RoverWorld, SettledBodyPitchesWithTheSlopeAndRollsAcrossIt) {
  RoverWorldParams p = Params(models::TerrainType::kSteepIncline);
  p.terrain.undulation_m = 0.0;
  auto world = RoverWorld::Create(p);
  ASSERT_TRUE(world);
  const double slope = p.terrain.SlopeRad();  // 18 deg, rising along +x
  const core::SE3 up = world->SettledPose(0, 0, 0.0), across = world->SettledPose(0, 0, 90 * kDeg);
  EXPECT_NEAR(std::asin(up.rotation()(2, 0)), slope, 1e-9);       // nose up
  EXPECT_NEAR(std::asin(across.rotation()(2, 1)), -slope, 1e-9);  // heading +y: the left side is downhill
  EXPECT_NEAR(std::asin(across.rotation()(2, 0)), 0.0, 1e-9);     // and the nose level
  EXPECT_NEAR(up.translation().z(), p.body.clearance_m * std::cos(slope), 1e-9);
}

TEST(RoverWorld, RegolithTexturePrefilterKeepsTheMeanAtRange) {
  RoverWorldParams p = Params(models::TerrainType::kFlat);
  p.rocks.clear();
  p.terrain.undulation_m = 0.0;
  p.terrain.size_m = 20.0;  // the far view sees 1.1 m of it
  auto world = RoverWorld::Create(p);
  ASSERT_TRUE(world);
  core::PinholeCamera cam;
  cam.width_px = 120, cam.height_px = 120, cam.fx = cam.fy = 1290.0, cam.cx = cam.cy = 59.5;
  const Renderer renderer(core::Camera(cam), {.supersampling = 4});
  SensorModel sensor;
  sensor.format = PixelFormat::kF32, sensor.shot_noise = false, sensor.read_noise_electrons = 0.0;
  auto view = [&](double range_m, double x = 0.3, double y = 0.2) {  // looking straight down from range_m
    const core::SE3 wMc = core::LookAt(core::Vec3(x, y, range_m), core::Vec3(x, y, 0), core::Vec3(1, 0, 0));
    const RenderOutput out = renderer.Render(world->scene(), wMc, world->lighting(), sensor);
    cv::Scalar mean, sd;
    cv::meanStdDev(out.radiance, mean, sd);
    return std::pair{mean[0], sd[0] / mean[0]};
  };
  // One near view sees about one cell of the coarsest octave: average nine of them over
  // the far view's footprint (1.1 m) for the region's mean.
  double near_mean = 0.0, near_contrast = 0.0;
  for (int i = 0; i < 9; ++i) {
    const auto [m, c] = view(1.5, 0.3 + 0.35 * (i % 3 - 1), 0.2 + 0.35 * (i / 3 - 1));
    near_mean += m / 9.0, near_contrast += c / 9.0;
  }
  const auto [far_mean, far_contrast] = view(12.0);
  EXPECT_NEAR(far_mean / near_mean, 1.0, 0.1);
  EXPECT_GT(near_contrast, 0.05);  // low-contrast but textured
  EXPECT_LT(near_contrast, 0.5);
  EXPECT_GT(far_contrast, 0.02);
}

}  // namespace
}  // namespace homing::sim
