// The renderer against analytic ground truth: rendered silhouette edges of a cube and of
// the satellite within 0.5 px of the projection of the model through core's camera
// (pinhole with strong distortion, and CAHVOR), range equal to the ray distance, the id
// mask equal to independent ray casts, visible-edge ground truth, and determinism.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "homing/core/camera_conversion.hpp"
#include "homing/core/look_at.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/terrain.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/visible_edges.hpp"

namespace homing::sim {
namespace {

using core::SE3;
using core::Vec2;
using core::Vec3;

core::PinholeCamera LabCamera(bool distorted) {
  core::PinholeCamera c;
  c.width_px = 640;
  c.height_px = 480;
  c.fx = 880.0;
  c.fy = 878.0;
  c.cx = 321.3;
  c.cy = 238.7;
  if (distorted) c.distortion = core::Distortion{-0.25, 0.08, 0.0015, -0.001, 0, 0, 0, 0};
  return c;
}

using core::LookAt;

float Bilinear(const cv::Mat& img, const Vec2& p) {
  const int x = int(std::floor(p.x())), y = int(std::floor(p.y()));
  if (x < 0 || y < 0 || x + 1 >= img.cols || y + 1 >= img.rows) return std::nanf("");
  const float fx = float(p.x() - x), fy = float(p.y() - y);
  return (1 - fx) * (1 - fy) * img.at<float>(y, x) + fx * (1 - fy) * img.at<float>(y, x + 1) +
         (1 - fx) * fy * img.at<float>(y + 1, x) + fx * fy * img.at<float>(y + 1, x + 1);
}

// Signed distance (px, along the outward normal) from the projected model edge to the
// 50 % level of the rendered radiance profile, at one sample of a silhouette edge.
std::optional<double> EdgeOffset(const cv::Mat& radiance, const core::Camera& cam, const SE3& cMw, const Vec3& p,
                                 const Vec3& along, const Vec2& inside_px) {
  auto project = [&](const Vec3& q) { return cam.Project(cMw * q); };
  const auto a = project(p), b = project(p + 1e-4 * along);
  if (!a || !b) return std::nullopt;
  const Vec2 t = (b->pixel - a->pixel).normalized();
  Vec2 n(-t.y(), t.x());
  if (n.dot(a->pixel - inside_px) < 0) n = -n;  // outward
  const float in = Bilinear(radiance, a->pixel - 3.0 * n), out = Bilinear(radiance, a->pixel + 3.0 * n);
  if (!std::isfinite(in) || !std::isfinite(out) || in - out < 1e-4f) return std::nullopt;
  const float level = 0.5f * (in + out);
  double prev_s = -3.0;
  float prev = in;
  for (double s = -3.0 + 0.02; s <= 3.0; s += 0.02) {
    const float v = Bilinear(radiance, a->pixel + s * n);
    if (prev >= level && v < level) return prev_s + (s - prev_s) * (prev - level) / (prev - v);
    prev = v, prev_s = s;
  }
  return std::nullopt;
}

struct EdgeStats {
  int samples = 0;
  double max_abs = 0.0, mean_abs = 0.0;
};

Lighting AmbientOnly() {
  Lighting l;
  l.ambient = 1.0;  // uniform: every face of one material has the same radiance
  return l;
}

EdgeStats CubeSilhouetteError(const core::Camera& cam, int supersampling) {
  auto scene = models::RayScene::Create();
  const double side = 0.084;  // ViSP's mbt/cube
  const SE3 wMo = SE3::FromThetaU(Vec3(-0.042, -0.042, -0.042), Vec3::Zero());
  EXPECT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(models::BuildCubeMesh(side)), wMo));
  scene->Commit();
  const SE3 wMc = LookAt(Vec3(0.12, -0.09, 0.35), Vec3(0.005, 0.01, 0), Vec3(0, 0, 1));
  RenderOptions opt;
  opt.supersampling = supersampling;
  const Renderer r(cam, opt);
  const RenderOutput out = r.Render(*scene, wMc, AmbientOnly(), SensorModel{});
  const SE3 cMw = wMc.Inverse();
  // Silhouette: cube edges with exactly one adjacent face towards the camera.
  const Vec3 eye = wMc.translation();
  EdgeStats st;
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) corners.push_back(wMo * Vec3(i & 1 ? side : 0, i & 2 ? side : 0, i & 4 ? side : 0));
  const Vec3 centre_w = wMo * Vec3::Constant(side / 2);
  const auto centre_px = cam.Project(cMw * centre_w);
  for (int a = 0; a < 8; ++a) {
    for (int bit = 0; bit < 3; ++bit) {
      const int b = a | (1 << bit);
      if (b == a) continue;
      // The two faces sharing edge a-b have normals along the two other axes.
      int facing = 0;
      for (int other = 0; other < 3; ++other) {
        if (other == bit) continue;
        Vec3 n = Vec3::Zero();
        n[other] = (a >> other) & 1 ? 1.0 : -1.0;
        n = wMo.rotation() * n;
        facing += n.dot(eye - corners[a]) > 0;
      }
      if (facing != 1) continue;
      for (double s = 0.1; s <= 0.9; s += 0.05) {
        const Vec3 p = corners[a] + s * (corners[b] - corners[a]);
        const auto off = EdgeOffset(out.radiance, cam, cMw, p, corners[b] - corners[a], centre_px->pixel);
        if (!off) continue;
        ++st.samples;
        st.max_abs = std::max(st.max_abs, std::abs(*off));
        st.mean_abs += std::abs(*off);
      }
    }
  }
  st.mean_abs /= std::max(1, st.samples);
  return st;
}

TEST(Renderer, CubeEdgesMatchTheDistortedPinholeProjection) {
  const EdgeStats st = CubeSilhouetteError(LabCamera(true), 4);
  std::printf("cube/pinhole: %d samples, mean %.3f px, max %.3f px\n", st.samples, st.mean_abs, st.max_abs);
  EXPECT_GE(st.samples, 60);
  EXPECT_LT(st.max_abs, 0.5);
  EXPECT_LT(st.mean_abs, 0.15);
}

TEST(Renderer, CubeEdgesMatchTheCahvorProjection) {
  core::PinholeCamera pin = LabCamera(false);
  pin.distortion.k1 = -0.2;
  const auto cahvor = core::PinholeToCahvor(pin, SE3());
  ASSERT_TRUE(cahvor);
  core::CahvorCamera m = *cahvor;
  m.O = Vec3(0.02, -0.01, 1.0).normalized();  // decentred distortion axis
  const EdgeStats st = CubeSilhouetteError(m, 4);
  std::printf("cube/cahvor: %d samples, mean %.3f px, max %.3f px\n", st.samples, st.mean_abs, st.max_abs);
  EXPECT_GE(st.samples, 60);
  EXPECT_LT(st.max_abs, 0.5);
  EXPECT_LT(st.mean_abs, 0.15);
}

TEST(Renderer, SatelliteWingTipEdgesMatchTheProjection) {
  const models::SatelliteParams p;
  auto scene = models::RayScene::Create();
  ASSERT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(models::BuildSatelliteMesh(p)), SE3()));
  scene->Commit();
  const double tip =
      p.bus_size_m.y() / 2 + p.yoke_length_m + p.panels_per_wing * (p.panel_length_m + p.panel_gap_m) - p.panel_gap_m;
  const Vec3 tip_centre(0, tip - p.panel_length_m / 2, p.panel_thickness_m / 2);
  const SE3 wMc = LookAt(Vec3(0, tip - 0.12, 0.25), tip_centre, Vec3(0, 1, 0));
  const core::Camera cam = LabCamera(true);
  RenderOptions opt;
  opt.supersampling = 4;
  const RenderOutput out = Renderer(cam, opt).Render(*scene, wMc, AmbientOnly(), SensorModel{});
  const SE3 cMw = wMc.Inverse();
  const auto centre_px = cam.Project(cMw * tip_centre);
  ASSERT_TRUE(centre_px);
  const double z = p.panel_thickness_m / 2, w = p.panel_width_m / 2, y0 = tip - p.panel_length_m;
  const std::pair<Vec3, Vec3> edges[] = {
      {Vec3(-w, tip, z), Vec3(w, tip, z)}, {Vec3(w, y0, z), Vec3(w, tip, z)}, {Vec3(-w, y0, z), Vec3(-w, tip, z)}};
  int samples = 0;
  double max_abs = 0, sum = 0;
  for (const auto& [a, b] : edges) {
    for (double s = 0.1; s <= 0.9; s += 0.05) {
      const auto off = EdgeOffset(out.radiance, cam, cMw, a + s * (b - a), b - a, centre_px->pixel);
      if (!off) continue;
      ++samples;
      max_abs = std::max(max_abs, std::abs(*off));
      sum += std::abs(*off);
    }
  }
  std::printf("satellite wing tip: %d samples, mean %.3f px, max %.3f px\n", samples, sum / samples, max_abs);
  EXPECT_GE(samples, 40);
  EXPECT_LT(max_abs, 0.5);
  EXPECT_LT(sum / samples, 0.15);
}

// The mean position, along a whole axis-aligned edge, of the rendered edge minus its
// projection, for an edge at subpixel phase `phase_px`: each row's edge is located by the
// area rule (a pixel covers [i - 1/2, i + 1/2), so the edge sits at the window's end
// minus the covered fraction summed over the window), exact for a pixel-area integral.
// Returns the mean over rows and the spread (sd) from row to row.
std::pair<double, double> AxisAlignedEdgeBias(int supersampling, double phase_px) {
  core::PinholeCamera cam;
  cam.width_px = 100, cam.height_px = 160;
  cam.fx = cam.fy = 800.0, cam.cx = 50.0, cam.cy = 80.0;
  const double edge_u = 40.0 + phase_px;
  // The face z = 0 of a 0.2 m cube, 1 m in front of the camera (world = camera frame):
  // its left edge projects to u = edge_u down the whole image.
  auto scene = models::RayScene::Create();
  EXPECT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(models::BuildCubeMesh(0.2)),
                               SE3::FromThetaU(Vec3((edge_u - cam.cx) / cam.fx, -0.1, 1.0), Vec3::Zero())));
  scene->Commit();
  RenderOptions opt;
  opt.supersampling = supersampling;
  const RenderOutput out = Renderer(cam, opt).Render(*scene, SE3(), AmbientOnly(), SensorModel{});
  const float face = out.radiance.at<float>(80, 80);
  std::vector<double> err;
  const int lo = 40 - 4, hi = 40 + 5;
  for (int y = 10; y < 150; ++y) {
    double covered = 0.0;
    for (int x = lo; x <= hi; ++x) covered += out.radiance.at<float>(y, x) / face;
    err.push_back((hi + 0.5 - covered) - edge_u);
  }
  double mean = 0.0, var = 0.0;
  for (double e : err) mean += e / err.size();
  for (double e : err) var += (e - mean) * (e - mean) / err.size();
  return {mean, std::sqrt(var)};
}

// A regular s x s sample grid puts every pixel's samples at the same positions, so an
// axis-aligned edge renders up to 1/(2s) px off, coherently along its whole length (the
// sawtooth that biased the nominal approach's range by 0.27 %). The multi-jittered
// pattern must leave no coherent bias at any phase, only small independent per-row errors.
TEST(Renderer, AxisAlignedEdgesCarryNoCoherentSamplingBias) {
  for (int s : {2, 3}) {
    double worst = 0.0, worst_sd = 0.0;
    for (int k = 0; k < 10; ++k) {
      const auto [mean, sd] = AxisAlignedEdgeBias(s, 0.05 + 0.1 * k);
      worst = std::max(worst, std::abs(mean));
      worst_sd = std::max(worst_sd, sd);
    }
    std::printf("s = %d: worst mean edge bias %.4f px, worst row-to-row sd %.4f px\n", s, worst, worst_sd);
    EXPECT_LT(worst, 0.03) << "s = " << s;  // a regular grid: 0.24 px at s = 2, 0.15 at s = 3
    // One of the s^2 column slots holds the edge: its sample's coverage error has an sd of
    // at most 1 / (2 s^2) (Bernoulli); 20 % over it for the sd's estimate from 140 rows.
    EXPECT_LT(worst_sd, 1.2 * 0.5 / (s * s)) << "s = " << s;
  }
  // s = 1 samples the pixel centre: the edge snaps to the nearest pixel boundary.
  EXPECT_NEAR(AxisAlignedEdgeBias(1, 0.3).first, 0.2, 1e-6);
}

struct SatelliteShot {
  models::RayScene scene;
  SE3 wMc;
};

SatelliteShot Satellite(double distance_m) {
  auto scene = models::RayScene::Create();
  EXPECT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(models::BuildSatelliteMesh({})),
                               SE3::FromThetaU(Vec3::Zero(), Vec3(0.2, -0.3, 0.1))));
  scene->Commit();
  return {std::move(*scene), LookAt(Vec3(0.1, -0.2, distance_m), Vec3::Zero(), Vec3(0, 1, 0))};
}

TEST(Renderer, RangeAndIdMatchIndependentRayCasts) {
  SatelliteShot shot = Satellite(0.6);
  const core::PinholeCamera cam = LabCamera(true);
  RenderOptions opt;
  opt.supersampling = 2;
  const RenderOutput out = Renderer(cam, opt).Render(shot.scene, shot.wMc, AmbientOnly(), SensorModel{});
  int checked = 0, hits = 0;
  for (int y = 3; y < 480; y += 7) {
    for (int x = 5; x < 640; x += 7) {
      const auto ray = cam.Unproject(Vec2(x, y));
      ASSERT_TRUE(ray);
      const Vec3 d = shot.wMc.rotation() * ray->direction;
      const auto hit = shot.scene.Intersect(shot.wMc.translation().cast<float>(), d.cast<float>(), 0.0f, 100.0f);
      ++checked;
      const float range = out.range.at<float>(y, x);
      const int id = out.id.at<std::uint16_t>(y, x);
      if (!hit) {
        EXPECT_TRUE(std::isinf(range));
        EXPECT_EQ(id, 0);
        continue;
      }
      ++hits;
      EXPECT_NEAR(range, hit->t, 1e-5f);  // the ray distance from the projection centre
      const auto& mesh = shot.scene.mesh(0);
      EXPECT_EQ(out.part_labels.at(id - 1), "0/" + mesh.part_names[mesh.triangle_part[hit->triangle]]);
      // And the 3D point at that range projects back to the pixel.
      const auto back = cam.Project(ray->direction * range);
      EXPECT_NEAR((back->pixel - Vec2(x, y)).norm(), 0.0, 1e-3);
    }
  }
  EXPECT_GT(hits, 200);
  EXPECT_GT(checked - hits, 200);
}

TEST(Renderer, SameSeedSameImageOtherSeedOtherNoise) {
  SatelliteShot shot = Satellite(1.2);
  Lighting light;
  light.suns.push_back({Vec3(0.3, 0.4, 0.866).normalized(), 1.0, true});
  light.spots.push_back({Vec3(0.3, 0.3, 1.0), Vec3(-0.3, -0.3, -1.0).normalized(), 0.5, 0.2, 0.4, true});
  SensorModel sensor;
  sensor.seed = 7;
  const Renderer r(LabCamera(true), RenderOptions{});
  const cv::Mat a = r.Render(shot.scene, shot.wMc, light, sensor).image;
  const cv::Mat b = r.Render(shot.scene, shot.wMc, light, sensor).image;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  RenderOptions one_thread;
  one_thread.threads = 1;
  const cv::Mat c = Renderer(LabCamera(true), one_thread).Render(shot.scene, shot.wMc, light, sensor).image;
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);  // independent of the thread count
  sensor.seed = 8;
  const cv::Mat d = r.Render(shot.scene, shot.wMc, light, sensor).image;
  EXPECT_GT(cv::norm(a, d, cv::NORM_L1), 0.0);
}

TEST(Renderer, ShadowsDarkenWhatTheSunCannotSee) {
  // A small cube 5 cm above a large one, the sun 37 deg off vertical: the small cube's
  // shadow falls on the large cube's top face beside it.
  auto scene = models::RayScene::Create();
  auto cube = [](double s) { return std::make_shared<const models::TriangleMesh>(models::BuildCubeMesh(s)); };
  ASSERT_TRUE(scene->AddObject(cube(0.2), SE3::FromThetaU(Vec3(-0.1, -0.1, -0.2), Vec3::Zero())));
  ASSERT_TRUE(scene->AddObject(cube(0.04), SE3::FromThetaU(Vec3(-0.02, -0.02, 0.05), Vec3::Zero())));
  scene->Commit();
  Lighting light;
  light.ambient = 0.05;
  light.suns.push_back({Vec3(0.6, 0, 0.8), 1.0, true});
  const core::PinholeCamera cam = LabCamera(false);
  const SE3 wMc = LookAt(Vec3(0.0, -0.25, 0.6), Vec3(0, 0, 0), Vec3(0, 1, 0));
  auto radiance_at = [&](const RenderOutput& out, const Vec3& p) {
    const auto px = cam.Project(wMc.Inverse() * p);
    return out.radiance.at<float>(int(std::round(px->pixel.y())), int(std::round(px->pixel.x())));
  };
  RenderOptions opt;
  opt.supersampling = 1;
  const RenderOutput with = Renderer(cam, opt).Render(*scene, wMc, light, SensorModel{});
  light.suns[0].shadows = false;
  const RenderOutput without = Renderer(cam, opt).Render(*scene, wMc, light, SensorModel{});
  const float white = 0.85f / float(M_PI);
  // The shadow of the small cube (z 0.05..0.09) on z = 0 spans x in [-0.14, -0.02].
  const Vec3 in_shadow(-0.07, 0.0, 0.0), lit(0.07, 0.05, 0.0);
  EXPECT_NEAR(radiance_at(with, in_shadow), white * 0.05f, 1e-5f);  // ambient only
  EXPECT_GT(radiance_at(without, in_shadow), white * (0.05f + 0.7f));
  EXPECT_EQ(radiance_at(with, lit), radiance_at(without, lit));
  EXPECT_GT(radiance_at(with, lit), white * (0.05f + 0.7f));
}

// A smooth-shaded sphere (icosphere of 1280 faces, untextured) against Lambert's law:
// the incidence angle each lit pixel's radiance implies, against the true sphere's
// normal at its hit point (the worst difference, deg); flat shading of the same mesh, by
// the faces' own normals, as the contrast.
double WorstShadingAngleDeg(bool smooth) {
  models::RockParams p;
  p.radii_m = Vec3(0.2, 0.2, 0.2), p.bumpiness = 0.0, p.subdivisions = 3;
  models::TriangleMesh mesh = models::BuildRockMesh(p);
  mesh.materials[0].texture_contrast = 0.0f, mesh.materials[0].texture_relief = 0.0f;
  if (!smooth) mesh.vertex_normals.clear();
  auto scene = models::RayScene::Create();
  EXPECT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(mesh), SE3()));
  scene->Commit();
  Lighting light;
  light.ambient = 0.0;
  const Vec3 to_sun = Vec3(0.3, -0.5, 0.8).normalized();
  light.suns.push_back({to_sun, 1.0, true});
  const core::PinholeCamera cam = LabCamera(false);
  const SE3 wMc = LookAt(Vec3(0.1, -0.3, 1.0), Vec3(0, 0, 0), Vec3(0, 0, 1));
  RenderOptions opt;
  opt.supersampling = 1;
  const RenderOutput out = Renderer(cam, opt).Render(*scene, wMc, light, SensorModel{});
  const double white = mesh.materials[0].albedo / M_PI;
  double worst = 0.0;
  for (int y = 0; y < out.range.rows; ++y) {
    for (int x = 0; x < out.range.cols; ++x) {
      const float r = out.range.at<float>(y, x);
      if (!std::isfinite(r)) continue;
      const auto ray = cam.Unproject(Vec2(x, y));
      const Vec3 p_w = wMc * (ray->origin + r * ray->direction.normalized());
      const double cos_i = p_w.normalized().dot(to_sun);
      if (cos_i < 0.2) continue;  // the terminator, where a polyhedron's shadow differs from a sphere's
      const double shaded = std::acos(std::clamp(out.radiance.at<float>(y, x) / white, -1.0, 1.0));
      worst = std::max(worst, std::abs(shaded - std::acos(cos_i)) * 180.0 / M_PI);
    }
  }
  return worst;
}

TEST(Renderer, SmoothShadedSphereFollowsLambertOnTheTrueNormal) {
  const double smooth = WorstShadingAngleDeg(true), flat = WorstShadingAngleDeg(false);
  std::printf("worst shading-normal error: smooth %.2f deg, flat %.2f deg\n", smooth, flat);
  EXPECT_LT(smooth, 1.0);
  EXPECT_GT(flat, 5.0 * smooth);
}

TEST(VisibleEdges, HiddenEdgesOfACubeAreNotVisible) {
  auto scene = models::RayScene::Create();
  ASSERT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(models::BuildCubeMesh(0.1)), SE3()));
  scene->Commit();
  models::LineModel cube;
  for (int i = 0; i < 8; ++i) cube.points.emplace_back(i & 1 ? 0.1 : 0, i & 2 ? 0.1 : 0, i & 4 ? 0.1 : 0);
  // Looking down the main diagonal from (1,1,1): the edges at corner 0 are hidden, those at corner 7 visible.
  cube.lines = {{0, 1, "hidden_x", {}}, {0, 2, "hidden_y", {}}, {7, 6, "front_x", {}}, {7, 3, "front_z", {}}};
  const SE3 wMc = LookAt(Vec3(0.5, 0.45, 0.55), Vec3(0.05, 0.05, 0.05), Vec3(0, 0, 1));
  const auto samples = SampleModelEdges(*scene, 0, cube, LabCamera(false), wMc);
  int visible[4] = {0, 0, 0, 0}, total[4] = {0, 0, 0, 0};
  for (const auto& s : samples) {
    ++total[s.segment];
    visible[s.segment] += s.visible;
  }
  EXPECT_EQ(visible[0], 0);
  EXPECT_EQ(visible[1], 0);
  EXPECT_EQ(visible[2], total[2]);
  EXPECT_EQ(visible[3], total[3]);
  EXPECT_GT(total[2], 20);
}

TEST(VisibleEdges, DockingRingSeenFromTheFrontIsVisibleAndItsBackIsNot) {
  const models::SatelliteParams p;
  auto scene = models::RayScene::Create();
  ASSERT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(models::BuildSatelliteMesh(p)), SE3()));
  scene->Commit();
  const models::LineModel near = models::BuildSatelliteNearModel(p);
  const std::size_t n_segments = near.Segments().size();
  auto ring_visibility = [&](const Vec3& eye) {
    const SE3 wMc = LookAt(eye, p.DockingPort(), Vec3(0, 1, 0));
    int visible = 0, total = 0;
    for (const auto& e : SampleModelEdges(*scene, 0, near, LabCamera(false), wMc)) {
      if (e.segment != static_cast<int>(n_segments)) continue;  // circle 0: the ring's outer rim
      ++total;
      visible += e.visible;
    }
    return std::pair{visible, total};
  };
  const auto [front_visible, front_total] = ring_visibility(p.DockingPort() + Vec3(0.01, 0.02, 0.3));
  EXPECT_GT(front_total, 100);
  EXPECT_EQ(front_visible, front_total);
  const auto [back_visible, back_total] = ring_visibility(Vec3(0.01, 0.02, -0.4));  // behind the bus
  EXPECT_GT(back_total, 50);
  EXPECT_EQ(back_visible, 0);
}

}  // namespace
}  // namespace homing::sim
