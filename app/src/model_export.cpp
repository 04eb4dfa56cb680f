#include "model_export.hpp"

#include <numbers>

#include "homing/models/cao_io.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/models/relay_satellite.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/satellite_generator.hpp"

namespace homing::app {

std::expected<std::vector<std::filesystem::path>, std::string> ExportModels(const std::filesystem::path& out_dir) {
  const models::SatelliteParams p;
  std::vector<std::filesystem::path> written;
  const auto obj = out_dir / "mockup_1_50.obj";
  if (auto ok = models::WriteObj(obj, models::BuildSatelliteMesh(p)); !ok) return std::unexpected(ok.error());
  written.push_back(obj);
  written.push_back(out_dir / "mockup_1_50.mtl");
  const std::pair<const char*, models::LineModel> caos[] = {
      {"mockup_far.cao", models::BuildSatelliteFarModel(p)},
      {"mockup_near.cao", models::BuildSatelliteNearModel(p)},
      {"mockup_detailed.cao", models::BuildSatelliteDetailedModel(p)}};
  for (const auto& [name, model] : caos) {
    if (auto ok = models::WriteCao(out_dir / name, model); !ok) return std::unexpected(ok.error());
    written.push_back(out_dir / name);
  }
  // The second satellite, of another layout, and its singular variant (the
  // wing turned edge-on to the approach axis, as seed 004 IV.C.2 turns the mock-up's).
  models::RelaySatelliteParams edge_on;
  edge_on.wing_angle_rad = std::numbers::pi / 2;
  for (const auto& [prefix, r] : {std::pair{"relay", models::RelaySatelliteParams{}}, {"relay_edge_on", edge_on}}) {
    const auto relay_obj = out_dir / (std::string(prefix) + "_1_50.obj");
    if (auto ok = models::WriteObj(relay_obj, models::BuildRelaySatelliteMesh(r)); !ok)
      return std::unexpected(ok.error());
    written.push_back(relay_obj);
    written.push_back(out_dir / (std::string(prefix) + "_1_50.mtl"));
    const std::pair<std::string, models::LineModel> relay_caos[] = {
        {"_far.cao", models::BuildRelayFarModel(r)},
        {"_near.cao", models::BuildRelayNearModel(r)},
        {"_detailed.cao", models::BuildRelayDetailedModel(r)}};
    for (const auto& [suffix, model] : relay_caos) {
      const auto path = out_dir / (prefix + suffix);
      if (auto ok = models::WriteCao(path, model); !ok) return std::unexpected(ok.error());
      written.push_back(path);
    }
  }
  return written;
}

std::expected<std::vector<std::filesystem::path>, std::string> ExportGeneratedSatellite(
    std::uint64_t seed, const std::filesystem::path& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return std::unexpected(fmt::format("cannot create {}: {}", out_dir.string(), ec.message()));
  const auto obj = out_dir / fmt::format("satellite_{}.obj", seed);
  if (auto ok = models::WriteObj(obj, models::GenerateSatellite(seed).mesh); !ok) return std::unexpected(ok.error());
  return std::vector<std::filesystem::path>{obj};
}

}  // namespace homing::app
