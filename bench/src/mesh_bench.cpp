#include "homing/bench/mesh_bench.hpp"

#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>

#include "homing/core/atomic_file.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/models/mesh_primitives.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/models/satellite_generator.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::bench {
namespace {

// Binary STL: an 80-byte header, the count, and per triangle its normal, three corners and
// a 16-bit attribute.
std::string BinaryStl(const models::TriangleMesh& mesh) {
  std::string s(80, ' ');
  const auto put = [&s](const void* p, std::size_t n) { s.append(static_cast<const char*>(p), n); };
  const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
  put(&count, 4);
  for (const auto& t : mesh.triangles) {
    const models::Vec3f a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    const models::Vec3f n = (b - a).cross(c - a).normalized();
    for (const models::Vec3f* v : {&n, &a, &b, &c}) put(v->data(), 12);
    const std::uint16_t attribute = 0;
    put(&attribute, 2);
  }
  return s;
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// One load from the file to a tracker ready for its first frame, stage by stage.
std::expected<nlohmann::json, core::Error> TimedLoad(const std::filesystem::path& file) {
  const core::Camera camera(models::SpaceScaling{}.LabCamera());
  scenarios::TargetSpec spec;
  spec.mesh = file;
  spec.models = scenarios::MeshDerivedBands();
  nlohmann::json j;
  auto t0 = std::chrono::steady_clock::now();
  auto mesh = models::LoadMesh(file);
  if (!mesh) return std::unexpected(core::Error::BadInput(mesh.error()));
  j["read_ms"] = MsSince(t0);
  spec.opened_mesh = std::make_shared<const models::TriangleMesh>(std::move(*mesh));
  t0 = std::chrono::steady_clock::now();
  auto target = scenarios::LoadTarget(spec, &camera);
  if (!target) return std::unexpected(target.error());
  j["bands_ms"] = MsSince(t0);  // the crease edges once, each band's detail
  t0 = std::chrono::steady_clock::now();
  auto scene = models::RayScene::Create();
  if (!scene) return std::unexpected(core::Error::Internal(scene.error()));
  if (auto ok = scene->AddObject(target->mesh, core::SE3()); !ok)
    return std::unexpected(core::Error::Internal(ok.error()));
  scene->Commit();
  j["scene_ms"] = MsSince(t0);
  t0 = std::chrono::steady_clock::now();
  tracker::ModelTrackerConfig config;
  config.levels = target->Levels("C2");
  auto tracker = tracker::ModelTracker::Create(config, camera, &*scene);
  if (!tracker) return std::unexpected(core::Error::Internal(tracker.error()));
  j["tracker_ms"] = MsSince(t0);
  j["total_ms"] = j["read_ms"].get<double>() + j["bands_ms"].get<double>() + j["scene_ms"].get<double>() +
                  j["tracker_ms"].get<double>();
  std::vector<int> lines;
  for (const auto& level : target->c2) lines.push_back(static_cast<int>(level.model.lines.size()));
  j["band_lines"] = lines;
  return j;
}

}  // namespace

std::expected<std::string, core::Error> RunMeshBench(const std::filesystem::path& out_dir, const MeshBenchOptions& o) {
  // A generated satellite (tuning split) and, over its span, a million triangles of detail
  // mm apart (0.55 m across): the structure a far band tracks and the clutter of an export.
  models::TriangleMesh mesh = models::GenerateSatellite(7).mesh;
  const models::TriangleMesh detail = models::ScatteredBoxes(o.boxes, 0.0125, core::Vec3(0.0025, 0.002, 0.0015));
  mesh.Append(detail, core::SE3(core::Mat3::Identity(), core::Vec3::Constant(-0.27)));
  const std::filesystem::path stl = out_dir / "boxes.stl", obj = out_dir / "boxes.obj";
  if (auto ok = core::WriteFileAtomically(stl, BinaryStl(mesh)); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  if (auto ok = models::WriteObj(obj, mesh); !ok) return std::unexpected(core::Error::Io(ok.error()));
  const tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  nlohmann::json j;
  j["triangles"] = mesh.triangles.size();
  j["threads"] = 1;
  // The target is for a 10^6-triangle mesh, judged on every load (the first pays the cold
  // allocations a user's single load pays); a smaller mesh's run is not judged.
  const bool judged = mesh.triangles.size() >= 1000000;
  j["target"] = "a 10^6-triangle mesh ready to track in under 5 s on one core, every load";
  bool met = true;
  for (const auto& [name, file] : {std::pair{"obj", obj}, std::pair{"stl", stl}}) {
    std::vector<nlohmann::json> loads;
    for (int r = 0; r < std::max(1, o.repeats); ++r) {
      auto load = TimedLoad(file);
      if (!load) return std::unexpected(load.error());
      loads.push_back(*load);
    }
    nlohmann::json f;
    f["total_ms_every_load"] = nlohmann::json::array();
    for (const auto& l : loads) f["total_ms_every_load"].push_back(l["total_ms"]);
    const auto by_total = [](const auto& a, const auto& b) {
      return a["total_ms"].template get<double>() < b["total_ms"].template get<double>();
    };
    f["slowest"] = *std::max_element(loads.begin(), loads.end(), by_total);
    std::sort(loads.begin(), loads.end(), by_total);
    f["median"] = loads[loads.size() / 2];
    met = met && f["slowest"]["total_ms"].get<double>() < 5000.0;
    j[name] = f;
  }
  j["met"] = judged ? nlohmann::json(met) : nlohmann::json(nullptr);
  std::error_code ec;
  std::filesystem::remove(stl, ec);  // hundreds of MB of input, not results
  std::filesystem::remove(obj, ec);
  std::filesystem::remove(std::filesystem::path(obj).replace_extension(".mtl"), ec);
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  return text;
}

}  // namespace homing::bench
