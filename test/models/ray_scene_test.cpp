// The Embree ray scene: distances, normals, object ids, packets equal single rays,
// occlusion, and moving an object by its instance transform.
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

}  // namespace
}  // namespace homing::models
