#include "homing/sim/renderer.hpp"

#include "procedural_texture.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace homing::sim {
namespace {

using models::MaterialClass;
using models::Vec3f;

constexpr float kInvPi = static_cast<float>(1.0 / std::numbers::pi);

template <typename F>
void InArena(int threads, F&& f) {
  if (threads <= 0) {
    f();
  } else {
    tbb::task_arena arena(threads);
    arena.execute(f);
  }
}

// The s x s sample positions of pixel (x, y), offsets from its centre in [-1/2, 1/2):
// multi-jittered sampling (Chiu, Shirley and Wang 1994), shuffled per pixel. A regular
// s x s grid quantises a straight edge's coverage of a pixel to steps of 1/s, the same
// for every pixel along the edge: a rendered edge then sits up to 1/(2s) px from its true
// position, coherently along its whole length, and the error saw-tooths as the edge
// moves (at s = 2, a quarter pixel: the whole z error budget of the nominal approach at
// 1 m). Multi-jittered samples are stratified in 2D and also fall in s^2 distinct
// columns and rows, so coverage steps are 1/s^2, and the per-pixel shuffle and jitter
// make what remains independent from pixel to pixel, as a real pixel's area integral
// has no preferred positions at all. Deterministic (hashed), so renders are repeatable.
// s = 1 keeps the pixel centre: a point sample, no antialiasing.
std::vector<Eigen::Vector2d> MultiJitteredOffsets(int s, int x, int y) {
  if (s == 1) return {Eigen::Vector2d::Zero()};
  const int n = s * s;
  std::vector<int> column_slot(n), row_slot(n);  // sub-slot of sample (i, j) in its column / row
  for (int j = 0; j < s; ++j)
    for (int i = 0; i < s; ++i) column_slot[j * s + i] = j, row_slot[j * s + i] = i;
  std::uint32_t state = Hash(x, y, 0x6a09e667) | 1u;
  auto next = [&state](std::uint32_t m) {  // xorshift32, then a value in [0, m)
    state ^= state << 13, state ^= state >> 17, state ^= state << 5;
    return state % m;
  };
  auto unit = [&next] { return (next(1u << 24) + 0.5) / double(1u << 24); };
  // Shuffle the sub-column slots within each column and the sub-row slots within each row:
  // each keeps the n-rooks property (one sample per 1/n column and per 1/n row).
  for (int i = 0; i < s; ++i) {
    for (int a = s - 1; a > 0; --a) std::swap(column_slot[a * s + i], column_slot[int(next(a + 1)) * s + i]);
  }
  for (int j = 0; j < s; ++j) {
    for (int a = s - 1; a > 0; --a) std::swap(row_slot[j * s + a], row_slot[j * s + int(next(a + 1))]);
  }
  std::vector<Eigen::Vector2d> out(n);
  for (int j = 0; j < s; ++j) {
    for (int i = 0; i < s; ++i) {
      const int k = j * s + i;
      out[k] = Eigen::Vector2d((i * s + column_slot[k] + unit()) / n - 0.5, (j * s + row_slot[k] + unit()) / n - 0.5);
    }
  }
  return out;
}

struct LaneHit {
  bool hit = false;
  float t = 0;
  int object = -1, triangle = -1;
  Vec3f p, n_geo, n, v;  // point, geometric normal facing the ray, shading normal, to-camera
  const models::Material* material = nullptr;
  float albedo = 0;   // the material's, textured where it has a texture
  float range_m = 0;  // from the camera
};

// The mesh's vertex normals interpolated at the hit's barycentrics (object frame to world
// by R_wo), turned to the side of the geometric normal that faces the ray.
Vec3f SmoothNormal(const models::TriangleMesh& mesh, const Eigen::Matrix3f& R_wo, const LaneHit& L, float u, float v) {
  const Eigen::Vector3i& t = mesh.triangles[L.triangle];
  const Vec3f n_o =
      (1.0f - u - v) * mesh.vertex_normals[t[0]] + u * mesh.vertex_normals[t[1]] + v * mesh.vertex_normals[t[2]];
  const Vec3f n = (R_wo * n_o).normalized();
  return n.dot(L.n_geo) < 0.0f ? Vec3f(-n) : n;
}

// Lays out ray(x, y, k) for k < per_pixel samples of every pixel in 16-lane blocks.
template <typename RayOf>
Renderer::CameraRays LayOutRays(int width, int height, int per_pixel, const RayOf& ray) {
  Renderer::CameraRays out;
  out.lanes_per_row = width * per_pixel;
  out.blocks_per_row = (out.lanes_per_row + 15) / 16;
  out.blocks.resize(std::size_t(height) * out.blocks_per_row);
  std::vector<char> central(height, 1);
  tbb::parallel_for(0, height, [&](int y) {
    for (int x = 0; x < width; ++x) {
      const auto rays = ray(x, y);
      for (int k = 0; k < per_pixel; ++k) {
        const int lane = x * per_pixel + k;
        Renderer::RayBlock16& b = out.blocks[std::size_t(y) * out.blocks_per_row + lane / 16];
        const int i = lane % 16;
        if (!rays[k]) continue;  // outside the lens model: never hits
        const core::Vec3 &o = rays[k]->origin, &d = rays[k]->direction;
        b.dx[i] = float(d.x()), b.dy[i] = float(d.y()), b.dz[i] = float(d.z());
        b.ox[i] = float(o.x()), b.oy[i] = float(o.y()), b.oz[i] = float(o.z());
        if (b.ox[i] != 0.0f || b.oy[i] != 0.0f || b.oz[i] != 0.0f) central[y] = 0;
      }
    }
  });
  out.central = std::all_of(central.begin(), central.end(), [](char c) { return c != 0; });
  return out;
}

}  // namespace

Renderer::Renderer(core::Camera camera, RenderOptions options)
    : camera_(std::move(camera)), width_(camera_.width_px()), height_(camera_.height_px()), options_(options) {
  const int s = std::max(1, options_.supersampling);
  options_.supersampling = s;
  // The angle one pixel subtends at the image centre: a textured surface's footprint.
  const auto c0 = camera_.Unproject(core::Vec2(width_ / 2.0, height_ / 2.0));
  const auto c1 = camera_.Unproject(core::Vec2(width_ / 2.0 + 1.0, height_ / 2.0));
  pixel_angle_rad_ =
      c0 && c1 ? float(std::acos(std::clamp(c0->direction.normalized().dot(c1->direction.normalized()), -1.0, 1.0)))
               : 1e-3f;
  using Ray = decltype(camera_.Unproject(core::Vec2()));
  centres_ = LayOutRays(width_, height_, 1,
                        [&](int x, int y) { return std::vector<Ray>{camera_.Unproject(core::Vec2(x, y))}; });
  samples_ = LayOutRays(width_, height_, s * s, [&](int x, int y) {
    const auto offsets = MultiJitteredOffsets(s, x, y);
    std::vector<Ray> rays;
    for (const auto& d : offsets) rays.push_back(camera_.Unproject(core::Vec2(x + d.x(), y + d.y())));
    return rays;
  });
}

namespace {

// Block b of row y, rotated and placed by (R, t) into a world-frame packet; lanes past
// `count` and those without a ray are invalid. Returns the number of valid lanes.
int FillPacket(const Renderer::CameraRays& rays, int y, int b, const Eigen::Matrix3f& R, const Vec3f& t,
               models::RayPacket16& p) {
  const Renderer::RayBlock16& s = rays.blocks[std::size_t(y) * rays.blocks_per_row + b];
  const int count = std::min(16, rays.lanes_per_row - 16 * b);
  const float r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2), r20 = R(2, 0),
              r21 = R(2, 1), r22 = R(2, 2);
  int n = 0;
#pragma omp simd reduction(+ : n)
  for (int i = 0; i < 16; ++i) {
    const float x = s.dx[i], y = s.dy[i], z = s.dz[i];
    p.dx[i] = r00 * x + r01 * y + r02 * z, p.dy[i] = r10 * x + r11 * y + r12 * z, p.dz[i] = r20 * x + r21 * y + r22 * z;
    const int valid = i < count && (x != 0.0f || y != 0.0f || z != 0.0f);
    p.valid[i] = -valid;
    p.tnear[i] = 0.0f, p.tfar[i] = std::numeric_limits<float>::infinity();
    n += valid;
  }
  if (rays.central) {
    p.ox.fill(t.x()), p.oy.fill(t.y()), p.oz.fill(t.z());
    return n;
  }
#pragma omp simd
  for (int i = 0; i < 16; ++i) {
    const float x = s.ox[i], y = s.oy[i], z = s.oz[i];
    p.ox[i] = r00 * x + r01 * y + r02 * z + t.x(), p.oy[i] = r10 * x + r11 * y + r12 * z + t.y();
    p.oz[i] = r20 * x + r21 * y + r22 * z + t.z();
  }
  return n;
}

}  // namespace

RenderOutput Renderer::Render(const models::RayScene& scene, const core::SE3& wMc, const Lighting& lighting,
                              const SensorModel& sensor) const {
  RenderOutput out;
  Render(scene, wMc, lighting, sensor, out);
  return out;
}

namespace {

// One frame's shading: the camera's samples traced in 16-ray packets, each hit shaded by
// the ambient term and every light (hard shadows by occlusion packets), averaged per
// pixel, with the range and part id of the pixel-centre rays as ground truth.
class FrameShader {
 public:
  FrameShader(const models::RayScene& scene, const core::SE3& wMc, const Lighting& lighting,
              const RenderOptions& options, const Renderer::CameraRays& samples, const Renderer::CameraRays& centres,
              int width, float pixel_angle_rad, RenderOutput& out)
      : scene_(scene),
        lighting_(lighting),
        options_(options),
        samples_(samples),
        centres_(centres),
        width_(width),
        per_pixel_(options.supersampling * options.supersampling),
        R_(wMc.rotation().cast<float>()),
        T_(wMc.translation().cast<float>()),
        mli_freq_(1.0f / options.mli_cell_m),
        pixel_angle_rad_(pixel_angle_rad),
        out_(out) {
    part_offset_.assign(scene.object_count() + 1, 0);
    out.part_labels.clear();
    for (int o = 0; o < scene.object_count(); ++o) {
      part_offset_[o + 1] = part_offset_[o] + static_cast<int>(scene.mesh(o).part_names.size());
      for (const auto& name : scene.mesh(o).part_names) out.part_labels.push_back(fmt::format("{}/{}", o, name));
    }
    // World -> object transforms for the MLI texture, once per frame rather than per hit.
    oMw_.resize(scene.object_count());
    for (int o = 0; o < scene.object_count(); ++o) {
      meshes_.push_back(&scene.mesh(o));
      const core::SE3 inv = scene.pose(o).Inverse();
      oMw_[o] = {inv.rotation().cast<float>(), inv.translation().cast<float>()};
    }
  }

  void ShadeRow(int y) const;

 private:
  // The primary hits of a packet: lanes with their surface, the sky (stars) and the
  // ambient term in radiance.
  void ShadePrimary(const models::RayPacket16& rays, const models::HitPacket16& hits, LaneHit (&lane)[16],
                    float (&radiance)[16]) const;
  // One light's direct term for every lit lane (a shadow packet where it casts shadows).
  void AddLight(const LaneHit (&lane)[16], const Vec3f* dir_to_light, const float* irradiance, const float* dist,
                bool shadows, float (&radiance)[16]) const;
  void ShadeLights(const LaneHit (&lane)[16], float (&radiance)[16]) const;
  // The textured lanes' albedo and relief at their hits, prefiltered by their footprints:
  // one 16-lane noise evaluation per packet.
  void ApplyTextures(LaneHit (&lane)[16]) const;
  std::uint16_t PartId(int object, int triangle) const {
    return std::uint16_t(1 + part_offset_[object] + meshes_[object]->triangle_part[triangle]);
  }
  // Range and id of the row's pixel-centre rays (when the samples are not the centres).
  void TraceCentres(int y) const;

  const models::RayScene& scene_;
  const Lighting& lighting_;
  const RenderOptions& options_;
  const Renderer::CameraRays& samples_;
  const Renderer::CameraRays& centres_;
  int width_, per_pixel_;
  Eigen::Matrix3f R_;
  Vec3f T_;
  float mli_freq_;
  float pixel_angle_rad_;
  std::vector<int> part_offset_;
  std::vector<const models::TriangleMesh*> meshes_;  // scene_.mesh(o), looked up once per frame
  std::vector<std::pair<Eigen::Matrix3f, Vec3f>> oMw_;
  RenderOutput& out_;
};

void FrameShader::ShadePrimary(const models::RayPacket16& rays, const models::HitPacket16& hits, LaneHit (&lane)[16],
                               float (&radiance)[16]) const {
  for (int i = 0; i < 16; ++i) {
    if (!rays.valid[i]) continue;
    const Vec3f d(rays.dx[i], rays.dy[i], rays.dz[i]);
    if (hits.object[i] < 0) {
      if (options_.star_field) {  // sparse fixed stars: a hash of the direction cell
        const int cx = int(std::floor(d.x() / d.norm() * 900)), cy = int(std::floor(d.y() / d.norm() * 900)),
                  cz = int(std::floor(d.z() / d.norm() * 900));
        const std::uint32_t h = Hash(cx, cy, cz);
        if ((h & 1023u) == 0) radiance[i] = 0.3f * ((h >> 10) & 255u) / 255.0f;
      }
      continue;
    }
    LaneHit& L = lane[i];
    L.hit = true;
    L.t = hits.t[i];
    L.object = hits.object[i];
    L.triangle = hits.triangle[i];
    L.p = Vec3f(rays.ox[i], rays.oy[i], rays.oz[i]) + L.t * d;
    L.range_m = L.t * d.norm();
    L.n_geo = Vec3f(hits.nx[i], hits.ny[i], hits.nz[i]);
    if (L.n_geo.dot(d) > 0) L.n_geo = -L.n_geo;
    L.v = -d.normalized();
    const models::TriangleMesh& mesh = *meshes_[L.object];
    L.n = mesh.vertex_normals.empty() ? L.n_geo
                                      : SmoothNormal(mesh, oMw_[L.object].first.transpose(), L, hits.u[i], hits.v[i]);
    L.material = &mesh.materials[mesh.triangle_material[L.triangle]];
    if (L.material->material_class == MaterialClass::kMli) {
      // Crinkled film: perturb the normal by smooth noise fixed to the object.
      const Vec3f po = (oMw_[L.object].first * L.p + oMw_[L.object].second) * mli_freq_;
      Vec3f g(ValueNoise(po, 0), ValueNoise(po, 1), ValueNoise(po, 2));
      g -= g.dot(L.n) * L.n;
      L.n = (L.n + options_.mli_roughness * g).normalized();
    }
    L.albedo = L.material->albedo;
  }
  ApplyTextures(lane);
  for (int i = 0; i < 16; ++i) {
    if (lane[i].hit) radiance[i] = lane[i].albedo * kInvPi * float(lighting_.ambient);
  }
}

void FrameShader::ApplyTextures(LaneHit (&lane)[16]) const {
  NoiseQuery16 q;
  bool textured[16] = {}, any = false;
  for (int i = 0; i < 16; ++i) {
    const LaneHit& L = lane[i];
    textured[i] = L.hit && L.material->texture_contrast > 0.0f;
    if (!textured[i]) continue;
    const Vec3f po = oMw_[L.object].first * L.p + oMw_[L.object].second;
    q.x[i] = po.x(), q.y[i] = po.y(), q.z[i] = po.z();
    q.cell_m[i] = L.material->texture_cell_m;
    q.footprint_m[i] = L.range_m * pixel_angle_rad_;
    q.channel[i] = 97 * L.material->texture_seed;
    any = true;
  }
  if (!any) return;
  NoisePacket16 t;
  Fbm16(q, kFbmOctaves, t);
  for (int i = 0; i < 16; ++i) {
    if (!textured[i]) continue;
    LaneHit& L = lane[i];
    const models::Material& m = *L.material;
    L.albedo = std::max(0.0f, m.albedo * (1.0f + m.texture_contrast * t.value[i]));
    if (m.texture_relief <= 0.0f) continue;
    // Bump mapping: the normal tilts against the height field's slope (object frame to
    // world by the object's rotation, the transpose of oMw's).
    Vec3f g = oMw_[L.object].first.transpose() * Vec3f(t.gx[i], t.gy[i], t.gz[i]);
    g -= g.dot(L.n) * L.n;
    L.n = (L.n - m.texture_relief * g).normalized();
  }
}

void FrameShader::AddLight(const LaneHit (&lane)[16], const Vec3f* dir_to_light, const float* irradiance,
                           const float* dist, bool shadows, float (&radiance)[16]) const {
  models::RayPacket16 shadow;
  bool any = false;
  for (int i = 0; i < 16; ++i) {
    shadow.valid[i] = 0;
    if (!lane[i].hit || irradiance[i] <= 0.0f) continue;
    if (lane[i].n_geo.dot(dir_to_light[i]) <= 0.0f || lane[i].n.dot(dir_to_light[i]) <= 0.0f) continue;
    const Vec3f o = lane[i].p + 1e-5f * lane[i].n_geo;
    shadow.valid[i] = -1;
    shadow.ox[i] = o.x(), shadow.oy[i] = o.y(), shadow.oz[i] = o.z();
    shadow.dx[i] = dir_to_light[i].x(), shadow.dy[i] = dir_to_light[i].y(), shadow.dz[i] = dir_to_light[i].z();
    shadow.tnear[i] = 0.0f, shadow.tfar[i] = dist[i];
    any = true;
  }
  if (!any) return;
  std::array<int, 16> blocked{};
  if (shadows) scene_.Occluded16(shadow, blocked);
  for (int i = 0; i < 16; ++i) {
    if (!shadow.valid[i] || blocked[i]) continue;
    const LaneHit& L = lane[i];
    const models::Material& m = *L.material;
    const float cos_i = L.n.dot(dir_to_light[i]);
    float f = L.albedo * kInvPi;
    if (m.specular > 0.0f) {  // normalised Blinn-Phong
      const Vec3f h = (dir_to_light[i] + L.v).normalized();
      f += m.specular * (m.shininess + 8.0f) * (kInvPi / 8.0f) * std::pow(std::max(0.0f, L.n.dot(h)), m.shininess);
    }
    radiance[i] += f * irradiance[i] * cos_i;
  }
}

void FrameShader::ShadeLights(const LaneHit (&lane)[16], float (&radiance)[16]) const {
  Vec3f dirs[16];
  float irr[16], dist[16];
  for (const DirectionalLight& sun : lighting_.suns) {
    const Vec3f Ld = sun.direction_w.cast<float>();
    for (int i = 0; i < 16; ++i)
      dirs[i] = Ld, irr[i] = float(sun.irradiance), dist[i] = std::numeric_limits<float>::infinity();
    AddLight(lane, dirs, irr, dist, sun.shadows, radiance);
  }
  for (const SpotLight& spot : lighting_.spots) {
    const Vec3f P = spot.position_w.cast<float>(), axis = spot.axis_w.cast<float>();
    const float c_out = std::cos(float(spot.outer_half_angle_rad)), c_in = std::cos(float(spot.inner_half_angle_rad));
    for (int i = 0; i < 16; ++i) {
      irr[i] = 0.0f;
      if (!lane[i].hit) continue;
      const Vec3f to = P - lane[i].p;
      const float d2 = to.squaredNorm(), d = std::sqrt(d2);
      dirs[i] = to / d;
      dist[i] = d;
      irr[i] = float(spot.intensity) * Smoothstep(c_out, c_in, -dirs[i].dot(axis)) / d2;
    }
    AddLight(lane, dirs, irr, dist, spot.shadows, radiance);
  }
}

void FrameShader::ShadeRow(int y) const {
  float* rad = out_.radiance.ptr<float>(y);
  std::fill_n(out_.range.ptr<float>(y), width_, std::numeric_limits<float>::infinity());
  std::fill_n(out_.id.ptr<std::uint16_t>(y), width_, std::uint16_t{0});
  std::vector<float> acc(width_, 0.0f);
  for (int b = 0; b < samples_.blocks_per_row; ++b) {
    models::RayPacket16 rays;
    const std::size_t c = std::size_t(16) * b, count = std::min<std::size_t>(16, samples_.lanes_per_row - c);
    if (FillPacket(samples_, y, b, R_, T_, rays) == 0) continue;
    models::HitPacket16 hits;
    scene_.Intersect16(rays, hits);
    LaneHit lane[16];
    float radiance[16] = {};
    ShadePrimary(rays, hits, lane, radiance);
    bool any_hit = false;
    for (int i = 0; i < 16; ++i) any_hit = any_hit || lane[i].hit;
    if (any_hit) ShadeLights(lane, radiance);  // most packets of a space scene see only black sky
    if (per_pixel_ > 1) {
      for (std::size_t i = 0; i < count; ++i) acc[(c + i) / per_pixel_] += radiance[i];
      continue;
    }
    // Each sample is its pixel's centre: no division per sample, and ground truth from
    // the same hits.
    for (std::size_t i = 0; i < count; ++i) {
      acc[c + i] += radiance[i];
      if (!lane[i].hit) continue;
      const int x = int(c + i);
      out_.range.ptr<float>(y)[x] = lane[i].t * Vec3f(rays.dx[i], rays.dy[i], rays.dz[i]).norm();
      out_.id.ptr<std::uint16_t>(y)[x] = PartId(lane[i].object, lane[i].triangle);
    }
  }
  for (int x = 0; x < width_; ++x) rad[x] = acc[x] / per_pixel_;
  if (per_pixel_ > 1) TraceCentres(y);
}

void FrameShader::TraceCentres(int y) const {
  for (int b = 0; b < centres_.blocks_per_row; ++b) {
    models::RayPacket16 rays;
    const int x0 = 16 * b;
    const std::size_t count = std::min(16, width_ - x0);
    if (FillPacket(centres_, y, b, R_, T_, rays) == 0) continue;
    models::HitPacket16 hits;
    scene_.Intersect16(rays, hits);
    for (std::size_t i = 0; i < count; ++i) {
      if (!rays.valid[i] || hits.object[i] < 0) continue;
      out_.range.ptr<float>(y)[x0 + i] = hits.t[i] * Vec3f(rays.dx[i], rays.dy[i], rays.dz[i]).norm();
      out_.id.ptr<std::uint16_t>(y)[x0 + i] = PartId(hits.object[i], hits.triangle[i]);
    }
  }
}

}  // namespace

void Renderer::Render(const models::RayScene& scene, const core::SE3& wMc, const Lighting& lighting,
                      const SensorModel& sensor, RenderOutput& out) const {
  // Every radiance pixel is written by the shader; range and id only where a ray hits.
  out.radiance.create(height_, width_, CV_32F);
  out.range.create(height_, width_, CV_32F);
  out.id.create(height_, width_, CV_16U);
  const FrameShader shader(scene, wMc, lighting, options_, samples_, centres_, width_, pixel_angle_rad_, out);
  InArena(options_.threads, [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, height_, 4), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y < r.end(); ++y) shader.ShadeRow(y);
    });
    ApplySensor(out.radiance, sensor, out.image);
  });
}

void Renderer::TracePrimaryOnly(const models::RayScene& scene, const core::SE3& wMc) const {
  TraceRaysOnly(scene, wMc, Lighting{});
}

void Renderer::TraceRaysOnly(const models::RayScene& scene, const core::SE3& wMc, const Lighting& lighting) const {
  const Eigen::Matrix3f R = wMc.rotation().cast<float>();
  const Vec3f T = wMc.translation().cast<float>();
  auto trace_shadows = [&](const models::RayPacket16& rays, const models::HitPacket16& hits) {
    for (const DirectionalLight& sun : lighting.suns) {
      if (!sun.shadows) continue;
      models::RayPacket16 shadow;
      for (int i = 0; i < 16; ++i) {
        shadow.valid[i] = hits.object[i] >= 0 ? -1 : 0;
        shadow.ox[i] = rays.ox[i] + hits.t[i] * rays.dx[i], shadow.oy[i] = rays.oy[i] + hits.t[i] * rays.dy[i];
        shadow.oz[i] = rays.oz[i] + hits.t[i] * rays.dz[i];
        shadow.dx[i] = float(sun.direction_w.x()), shadow.dy[i] = float(sun.direction_w.y());
        shadow.dz[i] = float(sun.direction_w.z());
        shadow.tnear[i] = 1e-4f, shadow.tfar[i] = std::numeric_limits<float>::infinity();
      }
      std::array<int, 16> blocked;
      scene.Occluded16(shadow, blocked);
    }
  };
  InArena(options_.threads, [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, height_, 4), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y < r.end(); ++y) {
        for (int b = 0; b < samples_.blocks_per_row; ++b) {
          models::RayPacket16 rays;
          if (FillPacket(samples_, y, b, R, T, rays) == 0) continue;
          models::HitPacket16 hits;
          scene.Intersect16(rays, hits);
          trace_shadows(rays, hits);
        }
      }
    });
  });
}

}  // namespace homing::sim
