#pragma once
// The tracker tests' rendered world: the mock-up's mesh at the origin, the lab camera with
// a little distortion, and a sunlit render from a pose.
#include <gtest/gtest.h>

#include "homing/core/camera.hpp"
#include "homing/core/look_at.hpp"
#include "homing/models/satellite.hpp"
#include "homing/sim/renderer.hpp"

namespace homing::test {

inline core::PinholeCamera LabCameraWithDistortion() {
  core::PinholeCamera c;
  c.width_px = 640;
  c.height_px = 480;
  c.fx = c.fy = 880.0;
  c.cx = 319.5;
  c.cy = 239.5;
  c.distortion.k1 = -0.05;
  return c;
}

// cMo for a camera at `eye` (object frame) looking at `target`.
inline core::SE3 CameraLookingAt(const core::Vec3& eye, const core::Vec3& target) {
  return core::LookAt(eye, target, core::Vec3(0, 1, 0)).Inverse();
}

struct SatelliteWorld {
  models::SatelliteParams params;
  models::RayScene scene;
};

inline SatelliteWorld MakeSatelliteWorld() {
  SatelliteWorld w{models::SatelliteParams{}, std::move(*models::RayScene::Create())};
  EXPECT_TRUE(w.scene.AddObject(std::make_shared<const models::TriangleMesh>(models::BuildSatelliteMesh(w.params)),
                                core::SE3()));
  w.scene.Commit();
  return w;
}

// A render of any scene: one sun from sun_o (object frame) and an ambient term, shot and read
// noise of noise_e electrons (0: none).
inline cv::Mat RenderScene(const models::RayScene& scene, const core::Camera& camera, const core::SE3& cMo,
                           int supersampling, double noise_e, const core::Vec3& sun_o, double ambient) {
  sim::RenderOptions opt;
  opt.supersampling = supersampling;
  sim::Lighting light;
  light.ambient = ambient;
  light.suns.push_back({sun_o.normalized(), 1.0, true});
  sim::SensorModel sensor;
  sensor.shot_noise = noise_e > 0;
  sensor.read_noise_electrons = noise_e;
  return sim::Renderer(camera, opt).Render(scene, cMo.Inverse(), light, sensor).image;
}

inline cv::Mat RenderSatellite(const SatelliteWorld& w, const core::Camera& camera, const core::SE3& cMo,
                               int supersampling = 3, double noise_e = 0.0) {
  return RenderScene(w.scene, camera, cMo, supersampling, noise_e, core::Vec3(0.35, 0.25, 0.9), 0.05);
}

}  // namespace homing::test
