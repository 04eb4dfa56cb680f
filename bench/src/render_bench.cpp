#include "homing/bench/render_bench.hpp"

#include "median_time.hpp"
#include "navcam_scene.hpp"

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "homing/core/atomic_file.hpp"
#include "homing/core/look_at.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/rover_world.hpp"

namespace homing::bench {
namespace {

// The throughput target: a navcam stereo pair (2 x 1024x768, the textured Mars
// yard with its large rock, sun with shadows) as the rover kinds render it (one
// sample per pixel), and the same pair's primary rays alone (the Embree ceiling).
std::expected<nlohmann::json, core::Error> RoverPairBench(int frames) {
  auto world = NavcamBenchWorld();
  if (!world) return std::unexpected(world.error());
  const sim::Renderer renderer(core::Camera(NavcamBenchCamera()), {.supersampling = 1});
  const core::Vec3 rock = world->RockCentre(0);
  const core::SE3 sMl = core::LookAt(core::Vec3(rock.x() - 6.0, rock.y() + 0.1, 1.5), rock, core::Vec3(0, 0, 1));
  const core::SE3 sMr = sMl * core::SE3(core::Mat3::Identity(), core::Vec3(0.2, 0, 0));
  sim::SensorModel sensor;
  sensor.electrons_per_radiance = 80000.0;
  sim::RenderOutput buffers;
  const double pair_ms = MedianMs(frames, [&](int i) {
    for (const core::SE3* sMc : {&sMl, &sMr}) {
      sensor.frame_index = static_cast<std::uint64_t>(2 * i + (sMc == &sMr));
      renderer.Render(world->scene(), *sMc, world->lighting(), sensor, buffers);
    }
  });
  const double primary_ms = MedianMs(frames, [&](int) {
    renderer.TracePrimaryOnly(world->scene(), sMl);
    renderer.TracePrimaryOnly(world->scene(), sMr);
  });
  const double rays_ms = MedianMs(frames, [&](int) {
    renderer.TraceRaysOnly(world->scene(), sMl, world->lighting());
    renderer.TraceRaysOnly(world->scene(), sMr, world->lighting());
  });
  nlohmann::json j;
  j["image"] = "navcam stereo pair, 2 x 1024x768, 1 sample per pixel, rock at 6 m, sun with shadows";
  j["pair_ms_all_threads"] = pair_ms;
  j["primary_only_pair_ms_all_threads"] = primary_ms;
  // Embree's share: the same primary rays and one shadow ray per hit, nothing else.
  j["primary_and_shadow_rays_pair_ms_all_threads"] = rays_ms;
  j["target_pair_ms"] = 100.0;
  j["met"] = pair_ms < 100.0;
  return j;
}

// On the +z axis looking back at the approach face.
core::SE3 BenchCameraPose(double distance_m) {
  core::Mat3 R;
  R.col(0) = core::Vec3(1, 0, 0);
  R.col(1) = core::Vec3(0, -1, 0);
  R.col(2) = core::Vec3(0, 0, -1);
  return core::SE3(R, core::Vec3(0.02, -0.01, distance_m));
}

sim::Lighting BenchLighting() {
  sim::Lighting light;
  light.ambient = 0.03;
  light.suns.push_back({core::Vec3(0.4, 0.3, 0.866).normalized(), 1.0, true});
  return light;
}

}  // namespace

std::expected<std::string, core::Error> RunRenderBench(const std::filesystem::path& out_dir,
                                                       const RenderBenchOptions& o) {
  auto scene = models::BuildSatelliteScene(models::SatelliteParams{},
                                           core::SE3::FromThetaU(core::Vec3::Zero(), core::Vec3(0.15, -0.2, 0.05)));
  if (!scene) return std::unexpected(core::Error::Internal(scene.error()));
  core::PinholeCamera cam = models::SpaceScaling{}.LabCamera();
  cam.distortion.k1 = -0.05;
  const core::SE3 wMc = BenchCameraPose(o.distance_m);
  const sim::Lighting light = BenchLighting();
  sim::SensorModel sensor;

  sim::RenderOptions all, one;
  all.supersampling = one.supersampling = 1;
  one.threads = 1;
  const sim::Renderer r_all(cam, all), r_one(cam, one);
  sim::RenderOutput buffers;  // a frame loop reuses its buffers, as a simulation does
  auto frame = [&](const sim::Renderer& r) {
    return [&](int i) {
      sim::SensorModel s = sensor;
      s.frame_index = static_cast<std::uint64_t>(i);
      r.Render(*scene, wMc, light, s, buffers);
    };
  };
  const double frame_all = MedianMs(o.frames, frame(r_all));
  const double frame_one = MedianMs(o.frames, frame(r_one));
  const double primary_all = MedianMs(o.frames, [&](int) { r_all.TracePrimaryOnly(*scene, wMc); });
  sim::RenderOptions aa = all;
  aa.supersampling = 2;
  const sim::Renderer r_aa(cam, aa);
  const double frame_aa = MedianMs(o.frames, frame(r_aa));

  // Hit coverage of the frame, for context.
  const sim::RenderOutput shot = r_all.Render(*scene, wMc, light, sensor);
  const double coverage = cv::countNonZero(shot.id) / double(640 * 480);

  nlohmann::json j;
  j["width"] = 640;
  j["height"] = 480;
  j["distance_m"] = o.distance_m;
  j["supersampling"] = 1;
  j["threads_all"] = std::thread::hardware_concurrency();
  j["lighting"] = "sun with shadows, ambient, Blinn-Phong specular, MLI normal noise, Poisson + read noise";
  j["target_coverage"] = coverage;
  j["frame_ms_1_thread"] = frame_one;
  j["frame_ms_all_threads"] = frame_all;
  j["frame_ms_all_threads_2x2_antialiased"] = frame_aa;
  j["primary_ms_all_threads"] = primary_all;
  j["mrays_per_s"] = 640.0 * 480.0 / (primary_all * 1e3);
  j["cost_ratio"] = frame_all / primary_all;
  auto rover = RoverPairBench(std::max(3, o.frames / 3));
  if (!rover) return std::unexpected(rover.error());
  j["rover_navcam_pair"] = *rover;
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  return text;
}

}  // namespace homing::bench
