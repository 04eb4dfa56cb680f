#pragma once
// The Embree 3 ray scene: the only place homing calls Embree. A movable object is an
// instance of its mesh's own BVH (built once), so moving it only updates its transform
// and the small top-level BVH; a fixed object (terrain, rocks) is baked into the top
// level in world coordinates, which saves every ray the instance hop and the overlap of
// instance bounds (rover navcam primary rays 30 % faster). The renderer (sim/) and the
// tracker's visibility test (tracker/) both ask this scene.
#include <array>
#include <cstdint>
#include <expected>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "homing/models/mesh.hpp"

namespace homing::models {

struct RayHit {
  float t = 0.0f;     // distance along the (unit) ray direction
  int object = -1;    // AddObject() index
  int triangle = -1;  // triangle index in that object's mesh
  Vec3f normal_w;     // unit geometric normal in the world frame (mesh winding)
  Vec3f point_o;      // hit point in the object's frame
};

// 16 rays at once (Embree packets). Directions need not be unit; t is then in units of
// the direction's length. Inactive lanes have valid = 0.
struct alignas(64) RayPacket16 {
  std::array<int, 16> valid{};
  std::array<float, 16> ox{}, oy{}, oz{}, dx{}, dy{}, dz{}, tnear{}, tfar{};
};
struct alignas(64) HitPacket16 {
  std::array<float, 16> t{};  // +inf where nothing was hit
  std::array<int, 16> object{}, triangle{};
  std::array<float, 16> nx{}, ny{}, nz{};  // unit world geometric normal
  std::array<float, 16> u{}, v{};          // barycentric: the hit is (1-u-v) p0 + u p1 + v p2
};

// How an object is placed: movable objects take SetPose cheaply; fixed ones are traced
// faster, and a SetPose re-transforms their vertices and rebuilds the top level.
enum class Placement { kMovable, kFixed };

class RayScene {
 public:
  static std::expected<RayScene, std::string> Create();
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  ~RayScene();

  // Adds an object (`mesh` at pose wMo); returns its index. A movable object's BVH is
  // built here, once. Fails for an invalid or empty mesh.
  std::expected<int, std::string> AddObject(std::shared_ptr<const TriangleMesh> mesh, const core::SE3& wMo,
                                            Placement placement = Placement::kMovable);
  void SetPose(int object, const core::SE3& wMo);
  // Rebuilds the top level after AddObject/SetPose; queries need a committed scene.
  void Commit();

  std::optional<RayHit> Intersect(const Vec3f& origin, const Vec3f& unit_dir, float tnear, float tfar) const;
  bool Occluded(const Vec3f& origin, const Vec3f& unit_dir, float tnear, float tfar) const;
  // True if nothing blocks the segment from `from` to within tolerance_m of `point`
  // (the tolerance keeps a point on a surface from occluding itself).
  bool Visible(const Vec3f& from, const Vec3f& point, float tolerance_m = 2e-4f) const;
  // Packets are traced as coherent (Embree's COHERENT context: rays of neighbouring
  // pixels, or shadow rays from them toward one light), 3x faster than incoherent
  // traversal on the rendered terrain; give packets of unrelated rays to Intersect.
  void Intersect16(const RayPacket16& rays, HitPacket16& hits) const;
  // occluded[i] = 1 where lane i is blocked before tfar.
  void Occluded16(const RayPacket16& rays, std::array<int, 16>& occluded) const;

  int object_count() const;
  const TriangleMesh& mesh(int object) const;
  const core::SE3& pose(int object) const;

 private:
  struct Impl;
  explicit RayScene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace homing::models
