#include "homing/scenarios/arm_scene.hpp"

#include <memory>

namespace homing::scenarios {
namespace {

// A box of square section `w` from a to b (in its own frame).
models::TriangleMesh BoxBetween(const core::Vec3& a, const core::Vec3& b, double w, const std::string& material,
                                const std::string& part) {
  models::TriangleMesh m;
  const core::Vec3 axis = (b - a).norm() > 1e-9 ? (b - a).normalized() : core::Vec3::UnitZ();
  const core::Vec3 helper = std::abs(axis.z()) < 0.9 ? core::Vec3::UnitZ() : core::Vec3::UnitX();
  const core::Vec3 u = axis.cross(helper).normalized() * (w / 2), v = axis.cross(u).normalized() * (w / 2);
  const core::Vec3 a0 = a - axis * (w / 2), b0 = b + axis * (w / 2);  // rounded joints: a little past each end
  for (int i = 0; i < 8; ++i) {
    const core::Vec3 p = (i & 4 ? b0 : a0) + (i & 1 ? u : -u) + (i & 2 ? v : -v);
    m.vertices.push_back(p.cast<float>());
  }
  const int faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                            {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  const int mat = m.MaterialIndex(material), prt = m.PartIndex(part);
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangle_material.push_back(mat);
    m.triangle_part.push_back(prt);
  }
  return m;
}

}  // namespace

std::expected<ArmInScene, std::string> ArmInScene::Add(models::RayScene& scene, const arm::SerialChain& chain,
                                                       const core::SE3& wMf, double w) {
  ArmInScene a;
  a.chain_ = chain;
  a.wMf_ = wMf;
  const arm::JointVector zero = arm::JointVector::Zero(chain.dof());
  const auto frames = arm::LinkFrames(chain, zero);
  for (int i = 0; i < chain.dof(); ++i) {
    const arm::DhJoint& j = chain.joints[i];
    const core::SE3 prev = i == 0 ? core::SE3() : frames[i - 1];
    if (j.prismatic) {  // a fixed beam along the joint's travel, under the carriage
      const core::Vec3 z = prev.rotation().col(2), o = prev.translation();
      auto beam = BoxBetween(o + j.min_rad * z, o + j.max_rad * z, 1.5 * w, "metal_rail", chain.name + "_rail");
      auto id = scene.AddObject(std::make_shared<const models::TriangleMesh>(std::move(beam)), wMf * core::SE3());
      if (!id) return std::unexpected(id.error());
      a.objects_.push_back(-1);
      continue;
    }
    // The previous origin seen from this link's frame is constant for a revolute joint.
    const core::Vec3 from = frames[i].Inverse() * prev.translation();
    auto link = BoxBetween(from, core::Vec3::Zero(), w * (i < 3 ? 1.0 : 0.7), "white_paint_arm",
                           chain.name + "_link_" + std::to_string(i + 1));
    auto id = scene.AddObject(std::make_shared<const models::TriangleMesh>(std::move(link)), wMf * frames[i]);
    if (!id) return std::unexpected(id.error());
    a.objects_.push_back(*id);
  }
  return a;
}

void ArmInScene::Pose(models::RayScene& scene, const arm::JointVector& q) const {
  const auto frames = arm::LinkFrames(chain_, q);
  for (int i = 0; i < chain_.dof(); ++i)
    if (objects_[i] >= 0) scene.SetPose(objects_[i], wMf_ * frames[i]);
}

}  // namespace homing::scenarios
