// The parametric mock-up: dimensions at 1/50 scale, line models consistent with the
// mesh (every model segment lies on the mesh surface), and the seed 004 scaling.
#include <gtest/gtest.h>

#include <limits>

#include "homing/models/ray_scene.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/space_scaling.hpp"

namespace homing::models {
namespace {

TEST(Satellite, MeshHasEveryPartAtMockupScale) {
  const SatelliteParams p;
  const TriangleMesh m = BuildSatelliteMesh(p);
  ASSERT_TRUE(m.Validate());
  const auto box = m.Bounds();
  // Wing span ~ 2 * (bus/2 + yoke + 5 panels): about 0.6 m, i.e. ~30 m in space.
  EXPECT_NEAR(box.sizes().y(), 2 * (p.bus_size_m.y() / 2 + p.yoke_length_m + 5 * p.panel_length_m + 4 * p.panel_gap_m),
              1e-6);
  EXPECT_GT(box.sizes().y() * 50.0, 25.0);
  EXPECT_LT(box.sizes().y() * 50.0, 40.0);
  for (const char* part : {"bus", "docking_ring", "reflector_0", "reflector_3", "wing_-y_panel_4", "wing_+y_yoke"}) {
    EXPECT_NE(std::find(m.part_names.begin(), m.part_names.end(), part), m.part_names.end()) << part;
  }
}

// Distance from q to the mesh along +-n (within 5 mm), or +inf.
double SurfaceDistanceAlong(const RayScene& scene, const core::Vec3& q, const core::Vec3& n) {
  double best = std::numeric_limits<double>::infinity();
  for (double sign : {1.0, -1.0}) {
    const Vec3f d = (sign * n).normalized().cast<float>();
    if (const auto hit = scene.Intersect(q.cast<float>() - 0.005f * d, d, 0.0f, 0.01f)) {
      best = std::min(best, std::abs(hit->t - 0.005));
    }
  }
  return best;
}

TEST(Satellite, LineModelEdgesLieOnTheMeshSurface) {
  // Every face edge and circle of the three line models is an edge of the mesh: points
  // just inside each face (0.3 mm from the edge) are on the mesh surface, to within the
  // panel half-thickness that the line models ignore.
  const SatelliteParams p;
  auto scene = RayScene::Create();
  ASSERT_TRUE(scene);
  ASSERT_TRUE(scene->AddObject(std::make_shared<const TriangleMesh>(BuildSatelliteMesh(p)), core::SE3()));
  scene->Commit();
  const double tol = p.panel_thickness_m / 2 + 1e-4;
  for (const LineModel& model :
       {BuildSatelliteFarModel(p), BuildSatelliteNearModel(p), BuildSatelliteDetailedModel(p)}) {
    for (const ModelFace& f : model.faces) {
      core::Vec3 centroid = core::Vec3::Zero();
      for (int i : f.points) centroid += model.points[i] / double(f.points.size());
      const core::Vec3 n = (model.points[f.points[1]] - model.points[f.points[0]])
                               .cross(model.points[f.points[2]] - model.points[f.points[0]]);
      for (std::size_t e = 0; e < f.points.size(); ++e) {
        const core::Vec3 a = model.points[f.points[e]], b = model.points[f.points[(e + 1) % f.points.size()]];
        for (double s : {0.1, 0.5, 0.9}) {
          const core::Vec3 q = a + s * (b - a);
          const core::Vec3 inside = q + 3e-4 * (centroid - q).normalized();
          EXPECT_LT(SurfaceDistanceAlong(*scene, inside, n), tol) << f.name << " at " << q.transpose();
        }
      }
    }
    for (const ModelCircle& c : model.circles) {
      const core::Vec3 o = model.points[c.center];
      const core::Vec3 u = (model.points[c.p1] - o).normalized(), v = (model.points[c.p2] - o).normalized();
      for (int k = 0; k < 12; ++k) {
        const double ang = 2 * 3.141592653589793 * k / 12;
        // The surface lies inside an outer rim and outside an inner one: try both sides.
        const core::Vec3 dir = std::cos(ang) * u + std::sin(ang) * v;
        const double d = std::min(SurfaceDistanceAlong(*scene, o + (c.radius_m - 3e-4) * dir, u.cross(v)),
                                  SurfaceDistanceAlong(*scene, o + (c.radius_m + 3e-4) * dir, u.cross(v)));
        EXPECT_LT(d, tol) << c.name << " at angle " << ang;
      }
    }
    for (const ModelLine& l : model.lines) {  // yokes: the beam's top edges, probed just inside
      core::Vec3 q = 0.5 * (model.points[l.p1] + model.points[l.p2]);
      q.x() -= std::copysign(2e-4, q.x());
      EXPECT_LT(SurfaceDistanceAlong(*scene, q, core::Vec3::UnitZ()), 1e-3) << l.name;
    }
  }
  EXPECT_EQ(BuildSatelliteFarModel(p).faces.size(), 6u + 2u);
  EXPECT_EQ(BuildSatelliteDetailedModel(p).faces.size(), 6u + 2u * p.panels_per_wing);
  EXPECT_EQ(BuildSatelliteNearModel(p).circles.size(), 2u + 4u);
}

TEST(SpaceScaling, Seed004Figure5) {
  const SpaceScaling s;
  EXPECT_NEAR(s.ToSpaceDistance(1.56), 650.0, 10.0);  // seed: 1.56 m <-> 642 m
  EXPECT_NEAR(s.ToSpaceDistance(0.62), 258.0, 5.0);   // 0.62 m <-> 255 m
  EXPECT_NEAR(s.ToSpaceDistance(0.135), 56.0, 1.0);   // 0.135 m <-> 56 m
  EXPECT_NEAR(s.ToSpaceSpeed(0.015), 0.40, 0.02);     // 0.015 m/s at 15 Hz <-> 0.40 m/s at 1 Hz
  // A 640 px flight camera with 5 deg FoV has f = 7331 px; the lab camera keeping image
  // sizes equal at 1/50 scale and ratio 0.0024 has f = 880 px (about 40 deg FoV).
  EXPECT_NEAR(s.LabFocalPx(640), 879.7, 0.5);
}

}  // namespace
}  // namespace homing::models
