#include "gallery.hpp"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "homing/core/atomic_file.hpp"
#include "homing/core/look_at.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/visible_edges.hpp"

#include "homing/scenarios/run_summary.hpp"

namespace homing::app {
namespace {

using core::SE3;
using core::Vec3;

}  // namespace

std::expected<std::vector<std::filesystem::path>, std::string> WriteGallery(const std::filesystem::path& out_dir) {
  const core::PinholeCamera cam = models::SpaceScaling{}.LabCamera();
  sim::RenderOptions options;
  options.supersampling = 3;
  options.star_field = true;
  const sim::Renderer renderer(cam, options);

  struct Shot {
    const char* name;
    double distance_m;
    bool low_light;
    bool edge_on;
    const char* model;  // far, near, detailed
  };
  const Shot shots[] = {{"far_1.56m", 1.56, false, false, "far"},
                        {"mid_0.62m", 0.62, false, false, "detailed"},
                        {"near_0.135m", 0.135, false, false, "near"},
                        {"low_light_0.62m", 0.62, true, false, "near"},
                        {"edge_on_0.9m", 0.9, false, true, "far"}};
  std::vector<std::filesystem::path> written;
  for (const Shot& s : shots) {
    models::SatelliteParams p;
    if (s.edge_on) p.wing_angle_rad = 1.5707963267948966;
    auto scene = models::BuildSatelliteScene(p);
    if (!scene) return std::unexpected(scene.error());
    const Vec3 target = s.distance_m < 0.3 ? p.DockingPort() : Vec3::Zero();
    const Vec3 eye = target + Vec3(0.08 * s.distance_m, -0.12 * s.distance_m, s.distance_m);
    const SE3 wMc = core::LookAt(eye, target, Vec3(0, 1, 0));
    sim::Lighting light;
    if (s.low_light) {
      light.ambient = 0.004;
      light.suns.push_back({Vec3(-0.5, 0.2, 0.84).normalized(), 0.12, true});
    } else {
      light.ambient = 0.02;
      light.suns.push_back({Vec3(0.4, 0.3, 0.866).normalized(), 1.0, true});
    }
    sim::SensorModel sensor;
    sensor.seed = 11;
    const sim::RenderOutput out = renderer.Render(*scene, wMc, light, sensor);
    const auto path = out_dir / fmt::format("{}.png", s.name);
    if (auto ok = scenarios::WritePngAtomically(path, out.image); !ok) return std::unexpected(ok.error());
    written.push_back(path);
    // The same frame with the visible edges of the line model drawn in green.
    const models::LineModel model = std::string(s.model) == "far"    ? models::BuildSatelliteFarModel(p)
                                    : std::string(s.model) == "near" ? models::BuildSatelliteNearModel(p)
                                                                     : models::BuildSatelliteDetailedModel(p);
    cv::Mat overlay;
    cv::cvtColor(out.image, overlay, cv::COLOR_GRAY2BGR);
    for (const auto& e : sim::SampleModelEdges(*scene, 0, model, cam, wMc, 1.0)) {
      if (e.visible)
        cv::circle(overlay, cv::Point(int(std::lround(e.pixel.x())), int(std::lround(e.pixel.y()))), 0,
                   cv::Scalar(0, 220, 0), -1);
    }
    const auto overlay_path = out_dir / fmt::format("{}_{}_model.png", s.name, s.model);
    if (auto ok = scenarios::WritePngAtomically(overlay_path, overlay); !ok) return std::unexpected(ok.error());
    written.push_back(overlay_path);
  }
  return written;
}

}  // namespace homing::app
