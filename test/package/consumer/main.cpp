// Renders the mock-up at 1 m through the installed homing::sim and tracks it for a few
// frames with homing::tracker (C2 models) from a 2 mm start error; exit 0 when the
// tracked pose is within 1 mm (0.1 % of the range) of the truth.
#include <cstdio>

#include "homing/core/look_at.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/presets.hpp"
#include "homing/tracker/model_tracker.hpp"

int main() {
  using namespace homing;
  const models::SatelliteParams params;
  auto scene = models::BuildSatelliteScene(params);
  if (!scene) return std::fprintf(stderr, "scene: %s\n", scene.error().c_str()), 2;
  const core::Camera camera = models::SpaceScaling{}.LabCamera();
  // On the docking axis at 1 m, looking at the mock-up's centre.
  const core::SE3 cMo = core::LookAt(core::Vec3(0, 0, 1.0), core::Vec3::Zero(), core::Vec3(0, 1, 0)).Inverse();
  sim::Lighting light;
  light.ambient = 0.03;
  light.suns.push_back({core::Vec3(0.35, 0.25, 0.9).normalized(), 1.0, true});
  const cv::Mat image = sim::Renderer(camera).Render(*scene, cMo.Inverse(), light, sim::SensorModel{}).image;
  tracker::ModelTrackerConfig config;
  config.levels =
      tracker::edge::PresetC2(models::BuildSatelliteFarModel(params), models::BuildSatelliteNearModel(params));
  auto tracker = tracker::ModelTracker::Create(config, camera, &*scene);
  if (!tracker) return std::fprintf(stderr, "tracker: %s\n", tracker.error().c_str()), 2;
  tracker->Initialize(core::SE3(cMo.rotation(), cMo.translation() + core::Vec3(0.002, -0.001, 0.0)));
  int found = 0;
  for (int k = 0; k < 5; ++k) found += tracker->Track(image).target_found;
  const double error_mm = 1e3 * (tracker->pose().translation() - cMo.translation()).norm();
  std::printf("consumer: %d of 5 frames tracked, pose within %.3f mm of the truth\n", found, error_mm);
  return found == 5 && error_mm < 1.0 ? 0 : 1;
}
