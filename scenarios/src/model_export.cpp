#include "homing/scenarios/model_export.hpp"

#include "homing/models/cao_io.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/models/satellite.hpp"

namespace homing::scenarios {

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
  return written;
}

}  // namespace homing::scenarios
