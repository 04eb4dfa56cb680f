#include "homing/models/ray_scene.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace homing::models {

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  struct Object {
    std::shared_ptr<const TriangleMesh> mesh;
    RTCScene blas = nullptr;   // movable: the mesh's own BVH, instanced in `top`
    unsigned geometry_id = 0;  // in `top`: the instance, or the fixed object's triangles
    core::SE3 wMo;
    Eigen::Matrix3f R_wo;  // for normals
  };
  std::vector<Object> objects;
  std::vector<std::vector<Vec3f>> face_normals;  // per object, object frame
  std::vector<int> object_of_geometry;           // top-level geometry id -> object index

  ~Impl() {
    for (auto& o : objects) {
      if (o.blas) rtcReleaseScene(o.blas);
    }
    if (top) rtcReleaseScene(top);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;
RayScene::~RayScene() = default;

std::expected<RayScene, std::string> RayScene::Create() {
  auto impl = std::make_unique<Impl>();
  // Embree 3.13's AVX-512 kernels (Debian bookworm's build) never return from packet
  // occlusion queries against instanced scenes on an AVX-512 Xeon (measured: the renderer's
  // shadow rays on a two-cube scene spin forever; the AVX2 and SSE kernels answer in
  // 0.1 s), so homing caps Embree at AVX2. HOMING_EMBREE_CONFIG replaces the whole config
  // string (Embree's own syntax, e.g. "max_isa=avx512,verbose=1") to try another.
  const char* config = std::getenv("HOMING_EMBREE_CONFIG");
  impl->device = rtcNewDevice(config != nullptr ? config : "max_isa=avx2");
  if (impl->device == nullptr)
    return std::unexpected(fmt::format("Embree device: error {}", int(rtcGetDeviceError(nullptr))));
  impl->top = rtcNewScene(impl->device);
  rtcSetSceneBuildQuality(impl->top, RTC_BUILD_QUALITY_LOW);  // a handful of instances, rebuilt per move
  rtcCommitScene(impl->top);
  return RayScene(std::move(impl));
}

namespace {
void SetInstanceTransform(RTCGeometry inst, const core::SE3& wMo) {
  float m[12];  // column-major 3x4
  const Eigen::Matrix3d& R = wMo.rotation();
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c * 3 + r] = static_cast<float>(R(r, c));
  for (int r = 0; r < 3; ++r) m[9 + r] = static_cast<float>(wMo.translation()[r]);
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
}

// The mesh's vertices at wMo (identity for a movable object's own BVH).
void WriteVertices(RTCGeometry g, const TriangleMesh& mesh, const core::SE3& wMo, bool create) {
  auto* v = static_cast<float*>(create ? rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), mesh.vertices.size())
                                       : rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, 0));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const core::Vec3 p = wMo * mesh.vertices[i].cast<double>();
    v[3 * i] = float(p.x()), v[3 * i + 1] = float(p.y()), v[3 * i + 2] = float(p.z());
  }
  if (!create) rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
}

// A committed triangle geometry of the mesh at wMo, and its object-frame face normals.
RTCGeometry TriangleGeometry(RTCDevice device, const TriangleMesh& mesh, const core::SE3& wMo,
                             std::vector<Vec3f>& normals) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  WriteVertices(g, mesh, wMo, true);
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangles.size()));
  normals.resize(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(t[k]);
    const Vec3f n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    normals[i] = n.norm() > 0 ? n.normalized() : Vec3f::UnitZ();
  }
  rtcCommitGeometry(g);
  return g;
}
}  // namespace

std::expected<int, std::string> RayScene::AddObject(std::shared_ptr<const TriangleMesh> mesh, const core::SE3& wMo,
                                                    Placement placement) {
  if (!mesh || mesh->empty()) return std::unexpected(std::string("mesh is empty"));
  if (auto ok = mesh->Validate(); !ok) return std::unexpected(ok.error());
  Impl& s = *impl_;
  std::vector<Vec3f> normals;
  RTCScene blas = nullptr;
  unsigned id = 0;
  if (placement == Placement::kFixed) {
    // Baked into the top level, which then holds many triangles: a better build and
    // watertight traversal there too.
    rtcSetSceneBuildQuality(s.top, RTC_BUILD_QUALITY_MEDIUM);
    rtcSetSceneFlags(s.top, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry g = TriangleGeometry(s.device, *mesh, wMo, normals);
    id = rtcAttachGeometry(s.top, g);
    rtcReleaseGeometry(g);
  } else {
    blas = rtcNewScene(s.device);
    rtcSetSceneBuildQuality(blas, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(blas, RTC_SCENE_FLAG_ROBUST);  // watertight: no rays through shared edges (terrain grids)
    RTCGeometry g = TriangleGeometry(s.device, *mesh, core::SE3(), normals);
    rtcAttachGeometry(blas, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(blas);
    RTCGeometry inst = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, blas);
    SetInstanceTransform(inst, wMo);
    rtcCommitGeometry(inst);
    id = rtcAttachGeometry(s.top, inst);
    rtcReleaseGeometry(inst);
  }
  s.objects.push_back({std::move(mesh), blas, id, wMo, wMo.rotation().cast<float>()});
  s.face_normals.push_back(std::move(normals));
  if (s.object_of_geometry.size() <= id) s.object_of_geometry.resize(id + 1, -1);
  s.object_of_geometry[id] = static_cast<int>(s.objects.size()) - 1;
  return static_cast<int>(s.objects.size()) - 1;
}

void RayScene::SetPose(int object, const core::SE3& wMo) {
  Impl::Object& o = impl_->objects.at(object);
  RTCGeometry g = rtcGetGeometry(impl_->top, o.geometry_id);
  if (o.blas) {
    SetInstanceTransform(g, wMo);
  } else {
    WriteVertices(g, *o.mesh, wMo, false);
  }
  rtcCommitGeometry(g);
  o.wMo = wMo;
  o.R_wo = wMo.rotation().cast<float>();
}

void RayScene::Commit() { rtcCommitScene(impl_->top); }

namespace {
// The object a hit belongs to: a movable object's instance, or a fixed object's own
// triangles in the top level.
int ObjectOfHit(const std::vector<int>& object_of_geometry, unsigned inst, unsigned geom) {
  const unsigned id = inst != RTC_INVALID_GEOMETRY_ID ? inst : geom;
  return id < object_of_geometry.size() ? object_of_geometry[id] : -1;
}
}  // namespace

std::optional<RayHit> RayScene::Intersect(const Vec3f& o, const Vec3f& d, float tnear, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = o.x(), rh.ray.org_y = o.y(), rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x(), rh.ray.dir_y = d.y(), rh.ray.dir_z = d.z();
  rh.ray.tnear = tnear, rh.ray.tfar = tfar, rh.ray.mask = 0xFFFFFFFF;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->top, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const int obj = ObjectOfHit(impl_->object_of_geometry, rh.hit.instID[0], rh.hit.geomID);
  if (obj < 0) return std::nullopt;
  const auto& ob = impl_->objects[obj];
  RayHit h;
  h.t = rh.ray.tfar;
  h.object = obj;
  h.triangle = static_cast<int>(rh.hit.primID);
  h.normal_w = ob.R_wo * impl_->face_normals[obj][h.triangle];
  h.point_o = (ob.wMo.Inverse() * (o + h.t * d).cast<double>()).cast<float>();
  return h;
}

bool RayScene::Occluded(const Vec3f& o, const Vec3f& d, float tnear, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r{};
  r.org_x = o.x(), r.org_y = o.y(), r.org_z = o.z();
  r.dir_x = d.x(), r.dir_y = d.y(), r.dir_z = d.z();
  r.tnear = tnear, r.tfar = tfar, r.mask = 0xFFFFFFFF;
  rtcOccluded1(impl_->top, &ctx, &r);
  return r.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

bool RayScene::Visible(const Vec3f& from, const Vec3f& point, float tolerance_m) const {
  const Vec3f d = point - from;
  const float dist = d.norm();
  if (!(dist > tolerance_m)) return true;
  return !Occluded(from, d / dist, 0.0f, dist - tolerance_m);
}

namespace {
// Packet copies array by array (each a few vector moves), not lane by lane.
template <typename RTCRayN>
void CopyRays(const RayPacket16& in, RTCRayN& r) {
  std::copy(in.ox.begin(), in.ox.end(), r.org_x), std::copy(in.oy.begin(), in.oy.end(), r.org_y);
  std::copy(in.oz.begin(), in.oz.end(), r.org_z), std::copy(in.dx.begin(), in.dx.end(), r.dir_x);
  std::copy(in.dy.begin(), in.dy.end(), r.dir_y), std::copy(in.dz.begin(), in.dz.end(), r.dir_z);
  std::copy(in.tnear.begin(), in.tnear.end(), r.tnear), std::copy(in.tfar.begin(), in.tfar.end(), r.tfar);
  std::fill_n(r.mask, 16, 0xFFFFFFFFu), std::fill_n(r.time, 16, 0.0f), std::fill_n(r.flags, 16, 0u);
  std::fill_n(r.id, 16, 0u);
}
}  // namespace

void RayScene::Intersect16(const RayPacket16& in, HitPacket16& out) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  CopyRays(in, rh.ray);
  std::fill_n(rh.hit.geomID, 16, RTC_INVALID_GEOMETRY_ID);
  std::fill_n(rh.hit.instID[0], 16, RTC_INVALID_GEOMETRY_ID);
  rtcIntersect16(in.valid.data(), impl_->top, &ctx, &rh);
  for (int i = 0; i < 16; ++i) {
    const int obj = in.valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID
                        ? ObjectOfHit(impl_->object_of_geometry, rh.hit.instID[0][i], rh.hit.geomID[i])
                        : -1;
    if (obj < 0) {
      out.t[i] = std::numeric_limits<float>::infinity();
      out.object[i] = out.triangle[i] = -1;
      continue;
    }
    out.t[i] = rh.ray.tfar[i];
    out.object[i] = obj;
    out.triangle[i] = static_cast<int>(rh.hit.primID[i]);
    const Vec3f n = impl_->objects[obj].R_wo * impl_->face_normals[obj][out.triangle[i]];
    out.nx[i] = n.x(), out.ny[i] = n.y(), out.nz[i] = n.z();
    out.u[i] = rh.hit.u[i], out.v[i] = rh.hit.v[i];
  }
}

void RayScene::Occluded16(const RayPacket16& in, std::array<int, 16>& occluded) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRay16 r;
  CopyRays(in, r);
  rtcOccluded16(in.valid.data(), impl_->top, &ctx, &r);
  for (int i = 0; i < 16; ++i) occluded[i] = in.valid[i] && r.tfar[i] < 0.0f;
}

int RayScene::object_count() const { return static_cast<int>(impl_->objects.size()); }
const TriangleMesh& RayScene::mesh(int object) const { return *impl_->objects.at(object).mesh; }
const core::SE3& RayScene::pose(int object) const { return impl_->objects.at(object).wMo; }

}  // namespace homing::models
