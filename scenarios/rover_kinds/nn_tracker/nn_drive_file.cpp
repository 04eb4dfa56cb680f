#include "homing/scenarios/nn_drive_file.hpp"
#include "homing/scenarios/scenario_fields.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/rover_scenario_file.hpp"

namespace homing::scenarios {
namespace {

std::expected<void, core::InputError> ReadCamera(const YamlFields& root, ForwardCameraConfig& k) {
  auto cam = root.Child("camera");
  if (!cam) return std::unexpected(cam.error());
  HOMING_TRY(cam->AllowOnly({"width_px", "height_px", "hfov_deg", "forward_m", "height_m", "tilt_deg",
                             "read_noise_electrons", "electrons_per_radiance"}));
  HOMING_TRY(cam->Read("width_px", k.width_px));
  HOMING_TRY(cam->Read("height_px", k.height_px));
  for (auto [key, v] : {std::pair{"hfov_deg", &k.hfov_deg},
                        {"forward_m", &k.forward_m},
                        {"height_m", &k.height_m},
                        {"tilt_deg", &k.tilt_deg},
                        {"read_noise_electrons", &k.read_noise_electrons},
                        {"electrons_per_radiance", &k.electrons_per_radiance}})
    HOMING_TRY(cam->Read(key, *v));
  return {};
}

// drive: {...}: NnDriveFields(), each read with its declared range.
std::expected<void, core::InputError> ReadDrive(const YamlFields& root, NnDriveConfig& c) {
  auto d = root.Child("drive");
  if (!d) return std::unexpected(d.error());
  core::OptionValues values;
  HOMING_TRY(ReadOptionFields(*d, NnDriveFields().Fields(), values));
  auto applied = NnDriveFields().Apply(values, c, "drive.");
  if (!applied) return std::unexpected(d->ErrorAtField(applied.error()));
  c = std::move(*applied);
  return {};
}

std::expected<void, core::InputError> ReadSurfaces(const YamlFields& root, NnDriveConfig& c) {
  auto items = root.Items("surfaces");
  if (!items) return std::unexpected(items.error());
  if (items->empty()) return {};
  c.surfaces.clear();
  for (const auto& f : *items) {
    NnDriveSurface s;
    HOMING_TRY(f.AllowOnly({"name", "terrain", "slope_deg", "slip_mean", "slip_sigma", "runs"}));
    HOMING_TRY(f.Read("name", s.name));
    std::string terrain(models::ToString(s.terrain));
    HOMING_TRY(f.Read("terrain", terrain));
    auto type = models::ParseTerrainType(terrain);
    if (!type) return std::unexpected(f.ErrorAt("terrain", type.error()));
    s.terrain = *type;
    HOMING_TRY(f.Read("slope_deg", s.slope_deg));
    HOMING_TRY(f.Read("slip_mean", s.slip_mean));
    HOMING_TRY(f.Read("slip_sigma", s.slip_sigma));
    HOMING_TRY(f.Read("runs", s.runs));
    c.surfaces.push_back(s);
  }
  return {};
}

std::expected<void, core::InputError> ReadTrackers(const YamlFields& root, NnDriveConfig& c) {
  HOMING_TRY(root.Read("extractors", c.extractors));
  auto rbf = root.Child("rbf");
  if (!rbf) return std::unexpected(rbf.error());
  auto& p = c.rbf;
  HOMING_TRY(rbf->AllowOnly({"roi_width_px", "roi_height_px", "search_radius_px", "counter_example_px", "weak_hits",
                             "strong_hits", "lost_reaction", "enlarge_factor", "max_search_radius_px"}));
  for (auto [key, v] : {std::pair{"roi_width_px", &p.roi_width_px},
                        {"roi_height_px", &p.roi_height_px},
                        {"search_radius_px", &p.search_radius_px},
                        {"counter_example_px", &p.counter_example_px},
                        {"weak_hits", &p.weak_hits},
                        {"strong_hits", &p.strong_hits},
                        {"max_search_radius_px", &p.max_search_radius_px}})
    HOMING_TRY(rbf->Read(key, *v));
  HOMING_TRY(rbf->Read("enlarge_factor", p.enlarge_factor));
  std::string reaction(tracker::target::ToString(p.lost_reaction));
  HOMING_TRY(rbf->Read("lost_reaction", reaction));
  auto r = tracker::target::ParseLostReaction(reaction);
  if (!r) return std::unexpected(rbf->ErrorAt("lost_reaction", r.error()));
  p.lost_reaction = *r;
  auto ncc = root.Child("ncc");
  if (!ncc) return std::unexpected(ncc.error());
  HOMING_TRY(ncc->AllowOnly({"template_px", "min_score"}));
  HOMING_TRY(ncc->Read("template_px", c.ncc_template_px));
  HOMING_TRY(ncc->Read("min_score", c.ncc_min_score));
  return {};
}

}  // namespace

std::expected<NnDriveConfig, core::InputError> ParseNnDrive(const YamlFields& root) {
  NnDriveConfig c;
  c.world.rocks = {sim::RockPlacement{}};
  c.world.rocks[0].rock.radii_m = core::Vec3(0.45, 0.65, 0.42);
  HOMING_TRY(root.AllowOnly({"kind", "name", "seed", "world", "target_rock", "camera", "drive", "surfaces",
                             "extractors", "goal_extractor", "rbf", "ncc", "wrong_px"}));
  HOMING_TRY(root.Read("name", c.name));
  int seed = 1;
  HOMING_TRY(root.Read("seed", seed));
  if (seed < 0) return std::unexpected(root.ErrorAt("seed", "must be >= 0"));
  c.seed = static_cast<std::uint64_t>(seed);
  HOMING_TRY(ReadRoverWorld(root, c.world));
  HOMING_TRY(root.Read("target_rock", c.target_rock));
  HOMING_TRY(ReadCamera(root, c.camera));
  HOMING_TRY(ReadDrive(root, c));
  HOMING_TRY(ReadSurfaces(root, c));
  HOMING_TRY(ReadTrackers(root, c));
  HOMING_TRY(root.Read("goal_extractor", c.goal_extractor));
  HOMING_TRY(root.Read("wrong_px", c.wrong_px, Range{NnDriveConfig::kMinWrongPx, NnDriveConfig::kMaxWrongPx, "px"}));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

}  // namespace homing::scenarios
