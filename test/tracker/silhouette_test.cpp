// The silhouette at the predicted pose: a smooth body has no crease along its side,
// so a line model from its mesh alone tracks its outline through contour edges (the facets'
// smooth edges, sampled where the surface turns away at the pose). Oracles: a noise-free
// render of a faceted cylinder with a fin, and the true pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "homing/core/se3.hpp"
#include "homing/models/mesh_edges.hpp"
#include "homing/models/mesh_primitives.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/edge_pyramid_modality.hpp"
#include "homing/tracker/edge/presets.hpp"
#include "homing/tracker/model_tracker.hpp"
#include "satellite_world.hpp"
#include "track_report.hpp"

namespace homing::tracker::edge {
namespace {

using test_report::FoundFractionOf;
using test_report::FoundOf;
using test_report::SitesOf;

using core::SE3;
using core::Vec3;

// A 12 cm tank of radius 2 cm along x (48 facets, smoothly shaded: no facet is an image
// edge) with flat end caps and a fin on top (its roll).
models::TriangleMesh Tank() {
  constexpr int kSegments = 48;
  constexpr double kRadius = 0.02, kHalfLength = 0.06;
  models::TriangleMesh m;
  const int material = m.MaterialIndex("white"), part = m.PartIndex("tank");
  auto add = [&](const Vec3& p, const Vec3& n) {
    m.vertices.push_back(p.cast<float>());
    m.vertex_normals.push_back(n.cast<float>());
    return static_cast<int>(m.vertices.size()) - 1;
  };
  auto triangle = [&](int a, int b, int c) {
    m.triangles.emplace_back(a, b, c);
    m.triangle_material.push_back(material);
    m.triangle_part.push_back(part);
  };
  auto radial = [&](int s) {
    const double t = 2 * M_PI * s / kSegments;
    return Vec3(0, std::cos(t), std::sin(t));
  };
  for (int s = 0; s < kSegments; ++s) {  // the side, counter-clockwise seen from outside
    const Vec3 r0 = radial(s), r1 = radial(s + 1);
    const int a = add(Vec3(-kHalfLength, 0, 0) + kRadius * r0, r0),
              b = add(Vec3(-kHalfLength, 0, 0) + kRadius * r1, r1);
    const int c = add(Vec3(kHalfLength, 0, 0) + kRadius * r1, r1), d = add(Vec3(kHalfLength, 0, 0) + kRadius * r0, r0);
    triangle(a, b, c);
    triangle(a, c, d);
  }
  for (const double x : {-kHalfLength, kHalfLength}) {  // the caps, their own (axial) normals
    const Vec3 n(x > 0 ? 1 : -1, 0, 0);
    const int centre = add(Vec3(x, 0, 0), n);
    for (int s = 0; s < kSegments; ++s) {
      const int a = add(Vec3(x, 0, 0) + kRadius * radial(s), n), b = add(Vec3(x, 0, 0) + kRadius * radial(s + 1), n);
      x > 0 ? triangle(centre, a, b) : triangle(centre, b, a);
    }
  }
  models::TriangleMesh fin;
  models::AddBox(fin, SE3(core::Mat3::Identity(), Vec3(0.01, 0.027, 0)), Vec3(0.03, 0.008, 0.003), "white", "fin");
  fin.vertex_normals = models::AreaWeightedVertexNormals(fin);  // a box's vertices are per face: flat
  m.Append(fin, SE3());
  return m;
}

struct Recovered {
  core::PoseError error;
  TrackResult result;
  int contour_sites = 0, contour_found = 0;
  double contour_residual_rms_px = 0.0;  // found contour sites' distance to their projection
};

Recovered RecoverTank(bool contour_edges) {
  const auto mesh = std::make_shared<const models::TriangleMesh>(Tank());
  auto scene = models::RayScene::Create();
  EXPECT_TRUE(scene->AddObject(mesh, SE3()));
  scene->Commit();
  const core::PinholeCamera camera = test::LabCameraWithDistortion();
  const SE3 truth = test::CameraLookingAt(Vec3(0.0, 0.10, 0.32), Vec3(0, 0, 0));
  sim::RenderOptions opt;
  opt.supersampling = 4;
  sim::Lighting light;
  light.ambient = 0.2;
  light.suns.push_back({Vec3(0.3, 0.8, 0.5).normalized(), 1.0, true});
  sim::SensorModel sensor;
  sensor.shot_noise = false;
  sensor.read_noise_electrons = 0.0;
  const cv::Mat image = sim::Renderer(camera, opt).Render(*scene, truth.Inverse(), light, sensor).image;

  models::CreaseParams creases;
  creases.contour_edges = contour_edges;
  const models::DetailParams detail{.focal_px = 880, .distance_m = 0.33, .min_length_px = 4, .min_separation_px = 6};
  const models::LineModel model = models::PruneForDistance(models::CreaseEdges(*mesh, creases), detail);
  ModelTrackerConfig config;
  config.levels = PresetC1(model);
  config.levels[0].params.sample_step_px = 5.0;
  auto tracker = ModelTracker::Create(config, camera, &*scene);
  EXPECT_TRUE(tracker) << tracker.error();
  tracker->Initialize(SE3::Exp((core::Twist() << 0.002, -0.0015, 0.003, 0.004, -0.003, 0.005).finished()) * truth);
  Recovered out;
  for (int frame = 0; frame < 4; ++frame) out.result = tracker->Track(image);
  out.error = core::PoseDifference(out.result.cMo, truth);
  // Features are numbered lines, face edges (none here), circles, then contour edges.
  const int first_contour = static_cast<int>(model.lines.size() + model.circles.size());
  double sum2 = 0.0;
  for (const EdgeSite& s : (*EdgesOf(tracker->modalities(0))).sites()) {
    if (s.feature < first_contour) continue;
    ++out.contour_sites;
    if (!s.found) continue;
    ++out.contour_found;
    const double r = (s.match - s.pixel).dot(s.normal);
    sum2 += r * r;
  }
  out.contour_residual_rms_px = out.contour_found > 0 ? std::sqrt(sum2 / out.contour_found) : 0.0;
  return out;
}

// Seen with its end caps edge-on (their rims are lines), the tank's side outlines are what
// fixes its axis: sites on them (two 12 cm lines, every 5 px where not behind the fin) find the rendered
// silhouette, and the pose is recovered within 0.15 mm and 0.25 deg (measured: 0.073 mm,
// 0.12 deg; contour residual 0.20 px rms). Without contour edges only the rims and the fin
// are tracked and the same start ends 11 deg off (measured, printed, not asserted), which
// the tracker's health reports as uncertain.
TEST(Silhouette, ASmoothBodysOutlineIsTrackedAtThePredictedPose) {
  const Recovered r = RecoverTank(true);
  std::printf("tank with contours: %.4f mm, %.4f deg, %d/%d sites, contour %d/%d, %.3f px rms\n",
              r.error.translation_m * 1e3, r.error.rotation_rad * 180 / M_PI, FoundOf(r.result), SitesOf(r.result),
              r.contour_found, r.contour_sites, r.contour_residual_rms_px);
  ASSERT_TRUE(r.result.target_found);
  EXPECT_GT(r.contour_sites, 80);
  EXPECT_GT(r.contour_found, 0.9 * r.contour_sites);
  EXPECT_LT(r.contour_residual_rms_px, 0.4);
  EXPECT_LT(r.error.translation_m, 1.5e-4);
  EXPECT_LT(r.error.rotation_rad * 180 / M_PI, 0.25);
  EXPECT_FALSE(r.result.uncertain);
  const Recovered without = RecoverTank(false);
  std::printf("tank without contour edges: %.4f mm, %.4f deg, %d/%d sites, uncertain %d\n",
              without.error.translation_m * 1e3, without.error.rotation_rad * 180 / M_PI, FoundOf(without.result),
              SitesOf(without.result), int(without.result.uncertain));
  EXPECT_EQ(without.contour_sites, 0);
  EXPECT_TRUE(without.result.uncertain);  // its covariance does not vouch for 1 % / 2 deg: not NORMAL
  EXPECT_LT(SitesOf(without.result), SitesOf(r.result) - 80);
}

}  // namespace
}  // namespace homing::tracker::edge
