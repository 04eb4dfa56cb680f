#include "homing/models/ray_scene.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <limits>

namespace homing::models {

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  struct Object {
    std::shared_ptr<const TriangleMesh> mesh;
    RTCScene blas = nullptr;
    unsigned instance_id = 0;
    core::SE3 wMo;
    Eigen::Matrix3f R_wo;  // for normals
  };
  std::vector<Object> objects;
  std::vector<std::vector<Vec3f>> face_normals;  // per object, object frame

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
  impl->device = rtcNewDevice(nullptr);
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
}  // namespace

std::expected<int, std::string> RayScene::AddObject(std::shared_ptr<const TriangleMesh> mesh, const core::SE3& wMo) {
  if (!mesh || mesh->empty()) return std::unexpected(std::string("mesh is empty"));
  if (auto ok = mesh->Validate(); !ok) return std::unexpected(ok.error());
  Impl& s = *impl_;
  RTCScene blas = rtcNewScene(s.device);
  rtcSetSceneBuildQuality(blas, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(blas, RTC_SCENE_FLAG_ROBUST);  // watertight: no rays through shared edges (terrain grids)
  RTCGeometry g = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh->vertices.size()));
  for (std::size_t i = 0; i < mesh->vertices.size(); ++i) {
    v[3 * i] = mesh->vertices[i].x(), v[3 * i + 1] = mesh->vertices[i].y(), v[3 * i + 2] = mesh->vertices[i].z();
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh->triangles.size()));
  std::vector<Vec3f> normals(mesh->triangles.size());
  for (std::size_t i = 0; i < mesh->triangles.size(); ++i) {
    const auto& t = mesh->triangles[i];
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(t[k]);
    const Vec3f n = (mesh->vertices[t[1]] - mesh->vertices[t[0]]).cross(mesh->vertices[t[2]] - mesh->vertices[t[0]]);
    normals[i] = n.norm() > 0 ? n.normalized() : Vec3f::UnitZ();
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(blas, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(blas);
  RTCGeometry inst = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, blas);
  SetInstanceTransform(inst, wMo);
  rtcCommitGeometry(inst);
  const unsigned id = rtcAttachGeometry(s.top, inst);
  rtcReleaseGeometry(inst);
  s.objects.push_back({std::move(mesh), blas, id, wMo, wMo.rotation().cast<float>()});
  s.face_normals.push_back(std::move(normals));
  return static_cast<int>(s.objects.size()) - 1;
}

void RayScene::SetPose(int object, const core::SE3& wMo) {
  Impl::Object& o = impl_->objects.at(object);
  RTCGeometry inst = rtcGetGeometry(impl_->top, o.instance_id);
  SetInstanceTransform(inst, wMo);
  rtcCommitGeometry(inst);
  o.wMo = wMo;
  o.R_wo = wMo.rotation().cast<float>();
}

void RayScene::Commit() { rtcCommitScene(impl_->top); }

namespace {
int ObjectOfInstance(std::size_t object_count, unsigned inst) {
  // Instances are attached in order, so the geometry id is the object index.
  return inst < object_count ? static_cast<int>(inst) : -1;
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
  const int obj = ObjectOfInstance(impl_->objects.size(), rh.hit.instID[0]);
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

void RayScene::Intersect16(const RayPacket16& in, HitPacket16& out) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  for (int i = 0; i < 16; ++i) {
    rh.ray.org_x[i] = in.ox[i], rh.ray.org_y[i] = in.oy[i], rh.ray.org_z[i] = in.oz[i];
    rh.ray.dir_x[i] = in.dx[i], rh.ray.dir_y[i] = in.dy[i], rh.ray.dir_z[i] = in.dz[i];
    rh.ray.tnear[i] = in.tnear[i], rh.ray.tfar[i] = in.tfar[i];
    rh.ray.mask[i] = 0xFFFFFFFF, rh.ray.time[i] = 0.0f, rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(in.valid.data(), impl_->top, &ctx, &rh);
  for (int i = 0; i < 16; ++i) {
    const int obj = in.valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID
                        ? ObjectOfInstance(impl_->objects.size(), rh.hit.instID[0][i])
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
  for (int i = 0; i < 16; ++i) {
    r.org_x[i] = in.ox[i], r.org_y[i] = in.oy[i], r.org_z[i] = in.oz[i];
    r.dir_x[i] = in.dx[i], r.dir_y[i] = in.dy[i], r.dir_z[i] = in.dz[i];
    r.tnear[i] = in.tnear[i], r.tfar[i] = in.tfar[i];
    r.mask[i] = 0xFFFFFFFF, r.time[i] = 0.0f, r.flags[i] = 0, r.id[i] = 0;
  }
  rtcOccluded16(in.valid.data(), impl_->top, &ctx, &r);
  for (int i = 0; i < 16; ++i) occluded[i] = in.valid[i] && r.tfar[i] < 0.0f;
}

int RayScene::object_count() const { return static_cast<int>(impl_->objects.size()); }
const TriangleMesh& RayScene::mesh(int object) const { return *impl_->objects.at(object).mesh; }
const core::SE3& RayScene::pose(int object) const { return impl_->objects.at(object).wMo; }

}  // namespace homing::models
