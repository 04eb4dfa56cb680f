#include "homing/scenarios/arm_scene.hpp"

#include <memory>

#include "homing/models/mesh_primitives.hpp"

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

// A Viper-like link in its own frame: a round arm from the previous joint to this one and
// a drum around this joint's axis (z of the link frame in standard DH).
models::TriangleMesh ViperLink(const core::Vec3& from, double w, const std::string& part) {
  models::TriangleMesh m;
  if (from.norm() > 1e-6) models::AddCylinderBetween(m, from, core::Vec3::Zero(), 0.5 * w, 24, "white_paint_arm", part);
  models::AddCylinderBetween(m, core::Vec3(0, 0, -0.65 * w), core::Vec3(0, 0, 0.65 * w), 0.62 * w, 24,
                             "white_paint_arm", part);
  return m;
}

// The rail's carriage and the arm's pedestal, in the rail joint's frame (z up).
models::TriangleMesh Carriage(const std::string& part) {
  models::TriangleMesh m;
  models::AddBox(m, core::SE3(core::Mat3::Identity(), core::Vec3(0, 0, 0.045)), core::Vec3(0.13, 0.13, 0.03),
                 "metal_carriage", part);
  models::AddCylinderBetween(m, core::Vec3(0, 0, 0.075), core::Vec3(0, 0, 0.22), 0.095, 32, "black_pedestal", part);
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
  auto add = [&](models::TriangleMesh mesh, const core::SE3& pose) {
    return scene.AddObject(std::make_shared<const models::TriangleMesh>(std::move(mesh)), pose);
  };
  for (int i = 0; i < chain.dof(); ++i) {
    const arm::DhJoint& j = chain.joints[i];
    const core::SE3 prev = i == 0 ? core::SE3() : frames[i - 1];
    if (j.prismatic) {  // a fixed beam along the joint's travel, and the carriage that runs on it
      const core::Vec3 z = prev.rotation().col(2), o = prev.translation();
      auto beam =
          add(BoxBetween(o + j.min_rad * z, o + j.max_rad * z, 1.5 * w, "metal_rail", chain.name + "_rail"), wMf);
      if (!beam) return std::unexpected(beam.error());
      auto carriage = add(Carriage(chain.name + "_carriage"), wMf * frames[i]);
      if (!carriage) return std::unexpected(carriage.error());
      a.objects_.push_back(*carriage);
      continue;
    }
    // The previous origin seen from this link's frame is constant for a revolute joint.
    const core::Vec3 from = frames[i].Inverse() * prev.translation();
    auto id =
        add(ViperLink(from, w * (i < 3 ? 1.0 : 0.7), chain.name + "_link_" + std::to_string(i + 1)), wMf * frames[i]);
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
