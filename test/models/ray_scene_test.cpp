// The Embree ray scene: distances, normals, object ids, packets equal single rays,
// occlusion, moving an object by its instance transform, and fixed objects (baked into
// the top level) giving the hits of movable ones.
#include <gtest/gtest.h>

#include <random>

#include "homing/models/ray_scene.hpp"
#include "homing/models/satellite.hpp"

namespace homing::models {
namespace {

using core::SE3;
using core::Vec3;

TEST(RayScene, DistanceNormalAndObjectOfAHit) {
  auto scene = RayScene::Create();
  ASSERT_TRUE(scene) << scene.error();
  auto cube = std::make_shared<const TriangleMesh>(BuildCubeMesh(0.1));  // [0, 0.1]^3
  const auto a = scene->AddObject(cube, SE3(core::Mat3::Identity(), Vec3(0, 0, 1)));
  const auto b = scene->AddObject(cube, SE3(core::Mat3::Identity(), Vec3(1, 0, 1)));
  ASSERT_TRUE(a && b);
  scene->Commit();
  const auto hit = scene->Intersect(Vec3f(0.05f, 0.05f, 0.0f), Vec3f(0, 0, 1), 0.0f, 100.0f);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 1.0f, 1e-6f);
  EXPECT_EQ(hit->object, *a);
  EXPECT_NEAR((hit->normal_w - Vec3f(0, 0, -1)).norm(), 0.0f, 1e-6f);  // the -z face, outward
  EXPECT_NEAR((hit->point_o - Vec3f(0.05f, 0.05f, 0.0f)).norm(), 0.0f, 1e-6f);
  const auto hit_b = scene->Intersect(Vec3f(1.02f, 0.07f, 0.0f), Vec3f(0, 0, 1), 0.0f, 100.0f);
  ASSERT_TRUE(hit_b);
  EXPECT_EQ(hit_b->object, *b);
  EXPECT_FALSE(scene->Intersect(Vec3f(0.5f, 0.05f, 0.0f), Vec3f(0, 0, 1), 0.0f, 100.0f));
  EXPECT_TRUE(scene->Occluded(Vec3f(0.05f, 0.05f, 0.0f), Vec3f(0, 0, 1), 0.0f, 100.0f));
  EXPECT_FALSE(scene->Occluded(Vec3f(0.05f, 0.05f, 0.0f), Vec3f(0, 0, 1), 0.0f, 0.99f));
}

TEST(RayScene, PacketsAgreeWithSingleRays) {
  auto scene = RayScene::Create();
  ASSERT_TRUE(scene);
  ASSERT_TRUE(scene->AddObject(std::make_shared<const TriangleMesh>(BuildSatelliteMesh({})),
                               SE3::FromThetaU(Vec3(0, 0, 0.6), Vec3(0.3, -0.2, 0.1))));
  scene->Commit();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.25f, 0.25f);
  for (int trial = 0; trial < 50; ++trial) {
    RayPacket16 rays;
    for (int i = 0; i < 16; ++i) {
      const Vec3f d = Vec3f(u(rng), u(rng) * 0.4f, 0.6f).normalized();
      rays.valid[i] = i % 5 != 4 ? -1 : 0;
      rays.ox[i] = rays.oy[i] = rays.oz[i] = 0.0f;
      rays.dx[i] = d.x(), rays.dy[i] = d.y(), rays.dz[i] = d.z();
      rays.tnear[i] = 0.0f, rays.tfar[i] = 10.0f;
    }
    HitPacket16 hits;
    scene->Intersect16(rays, hits);
    std::array<int, 16> occluded;
    scene->Occluded16(rays, occluded);
    for (int i = 0; i < 16; ++i) {
      const auto single = scene->Intersect(Vec3f::Zero(), Vec3f(rays.dx[i], rays.dy[i], rays.dz[i]), 0.0f, 10.0f);
      if (!rays.valid[i]) {
        EXPECT_EQ(hits.object[i], -1);
        continue;
      }
      EXPECT_EQ(single.has_value(), hits.object[i] >= 0);
      EXPECT_EQ(occluded[i] != 0, single.has_value());
      if (single) {
        EXPECT_FLOAT_EQ(hits.t[i], single->t);
        EXPECT_EQ(hits.triangle[i], single->triangle);
        // The barycentrics rebuild the hit point from the triangle's corners.
        const TriangleMesh& m = scene->mesh(hits.object[i]);
        const Eigen::Vector3i& tri = m.triangles[hits.triangle[i]];
        const Vec3f p_o = (1 - hits.u[i] - hits.v[i]) * m.vertices[tri[0]] + hits.u[i] * m.vertices[tri[1]] +
                          hits.v[i] * m.vertices[tri[2]];
        EXPECT_LT((p_o - single->point_o).norm(), 1e-5f);
      }
    }
  }
}

TEST(RayScene, MovingAnObjectUpdatesHitsWithoutRebuildingItsMesh) {
  auto scene = RayScene::Create();
  ASSERT_TRUE(scene);
  const auto id = scene->AddObject(std::make_shared<const TriangleMesh>(BuildCubeMesh(0.1)),
                                   SE3(core::Mat3::Identity(), Vec3(0, 0, 1)));
  ASSERT_TRUE(id);
  scene->Commit();
  scene->SetPose(*id, SE3(core::Mat3::Identity(), Vec3(0, 0, 2)));
  scene->Commit();
  const auto hit = scene->Intersect(Vec3f(0.05f, 0.05f, 0.0f), Vec3f(0, 0, 1), 0.0f, 100.0f);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 2.0f, 1e-6f);
  EXPECT_FALSE(scene->AddObject(std::make_shared<const TriangleMesh>(), SE3()));
}

// Two scenes with the same satellite at the same pose, one movable (an instance) and one
// fixed (world-frame triangles): every packet lane hits the same triangle at the same
// distance (to float rounding of the baked vertices), with the same normal, object and
// barycentrics; a second fixed object after it keeps its own index; and moving the fixed
// one re-bakes it.
TEST(RayScene, FixedObjectsHitAsMovableOnesAndCanStillMove) {
  auto movable = RayScene::Create(), fixed = RayScene::Create();
  ASSERT_TRUE(movable && fixed);
  auto sat = std::make_shared<const TriangleMesh>(BuildSatelliteMesh({}));
  auto cube = std::make_shared<const TriangleMesh>(BuildCubeMesh(0.1));
  const SE3 wMo = SE3::FromThetaU(Vec3(0, 0, 0.6), Vec3(0.3, -0.2, 0.1));
  const SE3 wMcube(core::Mat3::Identity(), Vec3(5, 0, 0));
  ASSERT_TRUE(movable->AddObject(sat, wMo) && movable->AddObject(cube, wMcube));
  ASSERT_TRUE(fixed->AddObject(sat, wMo, Placement::kFixed) && fixed->AddObject(cube, wMcube, Placement::kFixed));
  movable->Commit(), fixed->Commit();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.25f, 0.25f);
  int compared = 0;
  for (int trial = 0; trial < 50; ++trial) {
    RayPacket16 rays;
    for (int i = 0; i < 16; ++i) {
      const Vec3f d = Vec3f(u(rng), u(rng) * 0.4f, 0.6f).normalized();
      rays.valid[i] = -1;
      rays.dx[i] = d.x(), rays.dy[i] = d.y(), rays.dz[i] = d.z();
      rays.tfar[i] = 10.0f;
    }
    HitPacket16 a, b;
    movable->Intersect16(rays, a);
    fixed->Intersect16(rays, b);
    for (int i = 0; i < 16; ++i) {
      EXPECT_EQ(a.object[i], b.object[i]);
      if (a.object[i] < 0 || a.triangle[i] != b.triangle[i]) continue;  // a shared edge may go either way
      EXPECT_NEAR(a.t[i], b.t[i], 1e-5f);
      EXPECT_LT((Vec3f(a.nx[i], a.ny[i], a.nz[i]) - Vec3f(b.nx[i], b.ny[i], b.nz[i])).norm(), 1e-6f);
      EXPECT_NEAR(a.u[i], b.u[i], 1e-4f);
      EXPECT_NEAR(a.v[i], b.v[i], 1e-4f);
      ++compared;
    }
  }
  EXPECT_GT(compared, 60);  // lanes that hit (86 of 800 with this seed)
  const auto hit_cube = fixed->Intersect(Vec3f(5.05f, 0.05f, -1.0f), Vec3f(0, 0, 1), 0.0f, 100.0f);
  ASSERT_TRUE(hit_cube);
  EXPECT_EQ(hit_cube->object, 1);
  EXPECT_NEAR((hit_cube->point_o - Vec3f(0.05f, 0.05f, 0.0f)).norm(), 0.0f, 1e-6f);
  fixed->SetPose(1, SE3(core::Mat3::Identity(), Vec3(5, 0, 1)));
  fixed->Commit();
  const auto moved = fixed->Intersect(Vec3f(5.05f, 0.05f, -1.0f), Vec3f(0, 0, 1), 0.0f, 100.0f);
  ASSERT_TRUE(moved);
  EXPECT_NEAR(moved->t, 2.0f, 1e-6f);
  EXPECT_NEAR((moved->normal_w - Vec3f(0, 0, -1)).norm(), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace homing::models
