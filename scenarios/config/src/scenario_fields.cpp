#include "homing/scenarios/scenario_fields.hpp"

#include "homing/core/pose_perturbation.hpp"
#include "homing/tracker/modality_registry.hpp"

#include "homing/scenarios/homing_try.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

// modalities: [edge, klt] (any registered modalities; absent: edges only).
std::expected<void, core::InputError> ReadModalities(const YamlFields& f, std::vector<std::string>& names) {
  std::vector<std::string> read;
  HOMING_TRY(f.Read("modalities", read));
  if (read.empty()) return {};
  const auto& registry = tracker::ModalityRegistry::Global();
  for (const std::string& n : read) {
    if (registry.Find(n) == nullptr)
      return std::unexpected(
          f.ErrorAt("modalities", fmt::format("unknown modality '{}' ({})", core::ShownInput(n), registry.NameList())));
    if (std::count(read.begin(), read.end(), n) > 1)
      return std::unexpected(f.ErrorAt("modalities", fmt::format("'{}' is named twice", n)));
  }
  names = std::move(read);
  return {};
}

// Fields several kinds share.
std::expected<void, core::InputError> ReadSeed(const YamlFields& root, std::uint64_t& seed) {
  int value = static_cast<int>(seed);
  HOMING_TRY(root.Read("seed", value));
  if (value < 0) return std::unexpected(root.ErrorAt("seed", "must be >= 0"));
  seed = static_cast<std::uint64_t>(value);
  return {};
}

std::filesystem::path Resolve(const YamlFields& f, const std::string& value) { return f.PathOf(value); }

// render.distortion: {k1, k2, p1, p2, k3}, the blur fields, and the root's
// calibration_error: {focal_pct, principal_point_px: [dx, dy], k1_pct}.
std::expected<void, core::InputError> ReadImperfectCamera(const YamlFields& root, const YamlFields& render,
                                                          ImperfectCamera& c) {
  auto lens = render.Child("distortion");
  if (!lens) return std::unexpected(lens.error());
  HOMING_TRY(lens->AllowOnly({"k1", "k2", "p1", "p2", "k3"}));
  double* terms[] = {&c.lens.k1, &c.lens.k2, &c.lens.p1, &c.lens.p2, &c.lens.k3};
  const char* names[] = {"k1", "k2", "p1", "p2", "k3"};
  for (int i = 0; i < 5; ++i) {
    HOMING_TRY(lens->Read(names[i], *terms[i]));
    if (!(std::abs(*terms[i]) <= kMaxLensTerm))
      return std::unexpected(lens->ErrorAt(names[i], fmt::format("must be in [-{0}, {0}]", kMaxLensTerm)));
  }
  HOMING_TRY(render.Read("defocus_sigma_px", c.defocus_sigma_px));
  if (!(c.defocus_sigma_px >= 0.0 && c.defocus_sigma_px <= kMaxDefocusSigmaPx))
    return std::unexpected(
        render.ErrorAt("defocus_sigma_px", fmt::format("must be in [0, {}] px", kMaxDefocusSigmaPx)));
  HOMING_TRY(render.Read("motion_blur_px", c.motion_blur_px));
  if (!(c.motion_blur_px >= 0.0 && c.motion_blur_px <= kMaxMotionBlurPx))
    return std::unexpected(render.ErrorAt("motion_blur_px", fmt::format("must be in [0, {}] px", kMaxMotionBlurPx)));
  HOMING_TRY(render.Read("motion_blur_angle_deg", c.motion_blur_angle_deg));
  if (!(std::abs(c.motion_blur_angle_deg) <= kMaxMotionBlurAngleDeg))
    return std::unexpected(
        render.ErrorAt("motion_blur_angle_deg", fmt::format("must be in [-{0}, {0}] deg", kMaxMotionBlurAngleDeg)));
  auto cal = root.Child("calibration_error");
  if (!cal) return std::unexpected(cal.error());
  HOMING_TRY(cal->AllowOnly({"focal_pct", "principal_point_px", "k1_pct"}));
  HOMING_TRY(cal->Read("focal_pct", c.calibration.focal_pct));
  if (!(std::abs(c.calibration.focal_pct) <= core::kMaxFocalErrorPct))
    return std::unexpected(cal->ErrorAt("focal_pct", fmt::format("must be in [-{0}, {0}] %", core::kMaxFocalErrorPct)));
  std::vector<double> pp{0.0, 0.0};
  HOMING_TRY(cal->Read("principal_point_px", pp));
  if (!pp.empty() && pp.size() != 2) return std::unexpected(cal->ErrorAt("principal_point_px", "must be [dx, dy]"));
  if (pp.size() == 2) c.calibration.principal_point_px = core::Vec2(pp[0], pp[1]);
  if (!(c.calibration.principal_point_px.cwiseAbs().maxCoeff() <= core::kMaxPrincipalPointErrorPx))
    return std::unexpected(
        cal->ErrorAt("principal_point_px", fmt::format("each must be within {} px", core::kMaxPrincipalPointErrorPx)));
  HOMING_TRY(cal->Read("k1_pct", c.calibration.k1_pct));
  if (!(std::abs(c.calibration.k1_pct) <= core::kMaxK1ErrorPct))
    return std::unexpected(cal->ErrorAt("k1_pct", fmt::format("must be in [-{0}, {0}] %", core::kMaxK1ErrorPct)));
  return {};
}

std::expected<void, core::InputError> ReadCoarsePrior(const YamlFields& initial_error,
                                                      std::optional<core::CoarsePrior>& prior) {
  const std::vector<std::string> keys = initial_error.Keys();
  if (std::find(keys.begin(), keys.end(), std::string("coarse_prior")) == keys.end()) return {};
  auto f = initial_error.Child("coarse_prior");
  if (!f) return std::unexpected(f.error());
  HOMING_TRY(f->AllowOnly({"range_pct", "attitude_deg", "anywhere_in_image", "seed"}));
  core::CoarsePrior p;
  HOMING_TRY(f->Read("range_pct", p.range_pct));
  HOMING_TRY(f->Read("attitude_deg", p.attitude_deg));
  HOMING_TRY(f->Read("anywhere_in_image", p.anywhere_in_image));
  HOMING_TRY(ReadSeed(*f, p.seed));
  if (!(p.range_pct >= 0.0 && p.range_pct < 100.0))
    return std::unexpected(f->ErrorAt("range_pct", "must be in [0, 100)"));
  if (!(p.attitude_deg >= 0.0 && p.attitude_deg <= 180.0))
    return std::unexpected(f->ErrorAt("attitude_deg", "must be in [0, 180] deg"));
  prior = p;
  return {};
}

std::expected<void, core::InputError> ReadInitialError(const YamlFields& root, core::InitialPoseError& e,
                                                       const std::vector<std::string>& more_keys) {
  auto f = root.Child("initial_error");
  if (!f) return std::unexpected(f.error());
  std::vector<std::string> keys{"translation_pct", "rotation_deg", "seed"};
  keys.insert(keys.end(), more_keys.begin(), more_keys.end());
  HOMING_TRY(f->AllowOnly(keys));
  HOMING_TRY(f->Read("translation_pct", e.translation_pct));
  HOMING_TRY(f->Read("rotation_deg", e.rotation_deg));
  HOMING_TRY(ReadSeed(*f, e.seed));
  if (!(e.translation_pct >= 0.0 && e.translation_pct <= 100.0))
    return std::unexpected(f->ErrorAt("translation_pct", "must be in [0, 100] (% of the distance)"));
  if (!(e.rotation_deg >= 0.0 && e.rotation_deg <= 180.0))
    return std::unexpected(f->ErrorAt("rotation_deg", "must be in [0, 180] deg"));
  return {};
}

// tracker.<modality>: each registered modality's own fields, with the ranges it declares.
std::expected<void, core::InputError> ReadModalityOptions(const YamlFields& tracker,
                                                          const tracker::ModalityEntry& entry,
                                                          core::OptionValues& values) {
  auto f = tracker.Child(entry.name);
  if (!f) return std::unexpected(f.error());
  return ReadOptionFields(*f, entry.fields, values);
}

std::expected<void, core::InputError> ReadOptionFields(const YamlFields& f,
                                                       const std::vector<core::OptionField>& fields,
                                                       core::OptionValues& values) {
  std::vector<std::string> names;
  for (const core::OptionField& field : fields) names.push_back(field.name);
  HOMING_TRY(f.AllowOnly(names));
  for (const core::OptionField& field : fields) {
    const Range range{field.min, field.max, field.unit};
    double value = field.default_value;
    if (field.type == core::OptionType::kBoolean) {
      bool b = value != 0.0;
      HOMING_TRY(f.Read(field.name, b));
      value = b ? 1.0 : 0.0;
    } else if (field.type == core::OptionType::kInteger) {
      int i = static_cast<int>(value);
      HOMING_TRY(f.Read(field.name, i, range));
      value = i;
    } else {
      HOMING_TRY(f.Read(field.name, value, range));
    }
    if (value != field.default_value) values[field.name] = value;
  }
  return {};
}

// tracker: {constant_velocity, pyramid_levels[, modalities, <modality>: {...} for each
// registered one][, the health's fields (tracker_health_options.hpp)]}.
std::expected<void, core::InputError> ReadLargeMotionOptions(
    const YamlFields& root, bool& constant_velocity, int& pyramid_levels, std::vector<std::string>* modalities,
    std::map<std::string, core::OptionValues, std::less<>>* options, TrackerHealthOptions* health) {
  auto tracker = root.Child("tracker");
  if (!tracker) return std::unexpected(tracker.error());
  std::vector<std::string> allowed{"constant_velocity", "pyramid_levels"};
  if (health != nullptr) allowed.insert(allowed.end(), std::begin(kTrackerHealthKeys), std::end(kTrackerHealthKeys));
  if (modalities != nullptr) {
    const auto& registry = tracker::ModalityRegistry::Global();
    allowed.push_back("modalities");
    for (const std::string& name : registry.Names()) allowed.push_back(name);
    HOMING_TRY(tracker->AllowOnly(allowed));
    HOMING_TRY(ReadModalities(*tracker, *modalities));
    for (const std::string& name : registry.Names()) {
      core::OptionValues values;
      HOMING_TRY(ReadModalityOptions(*tracker, *registry.Find(name), values));
      if (!values.empty()) (*options)[name] = std::move(values);
    }
  } else {
    HOMING_TRY(tracker->AllowOnly(allowed));
  }
  HOMING_TRY(tracker->Read("constant_velocity", constant_velocity));
  HOMING_TRY(tracker->Read("pyramid_levels", pyramid_levels));
  if (health != nullptr) HOMING_TRY(ReadTrackerHealth(*tracker, *health));
  return {};
}

// render: {supersampling, read_noise_electrons, shot_noise[, mli_roughness][, distortion,
// defocus_sigma_px, motion_blur_px, motion_blur_angle_deg]}.
std::expected<void, core::InputError> ReadRender(const YamlFields& root, int& supersampling,
                                                 double& read_noise_electrons, bool& shot_noise, double* mli_roughness,
                                                 ImperfectCamera* imperfect) {
  auto render = root.Child("render");
  if (!render) return std::unexpected(render.error());
  if (mli_roughness != nullptr && imperfect != nullptr) {
    HOMING_TRY(render->AllowOnly({"supersampling", "read_noise_electrons", "shot_noise", "mli_roughness", "distortion",
                                  "defocus_sigma_px", "motion_blur_px", "motion_blur_angle_deg"}));
  } else if (imperfect != nullptr) {
    HOMING_TRY(render->AllowOnly({"supersampling", "read_noise_electrons", "shot_noise", "distortion",
                                  "defocus_sigma_px", "motion_blur_px", "motion_blur_angle_deg"}));
  } else if (mli_roughness != nullptr) {
    HOMING_TRY(render->AllowOnly({"supersampling", "read_noise_electrons", "shot_noise", "mli_roughness"}));
  } else {
    HOMING_TRY(render->AllowOnly({"supersampling", "read_noise_electrons", "shot_noise"}));
  }
  if (mli_roughness != nullptr) HOMING_TRY(render->Read("mli_roughness", *mli_roughness));
  HOMING_TRY(render->Read("supersampling", supersampling));
  HOMING_TRY(render->Read("read_noise_electrons", read_noise_electrons));
  if (!(read_noise_electrons >= 0 && read_noise_electrons <= 1000))
    return std::unexpected(render->ErrorAt("read_noise_electrons", "must be in [0, 1000] electrons"));
  HOMING_TRY(render->Read("shot_noise", shot_noise));
  if (imperfect != nullptr) HOMING_TRY(ReadImperfectCamera(root, *render, *imperfect));
  return {};
}

std::expected<void, core::InputError> ParseLighting(const YamlFields& root, sim::LightingSchedule& schedule) {
  auto lights = root.Items("lighting");
  if (!lights) return std::unexpected(lights.error());
  for (const YamlFields& l : *lights) {
    HOMING_TRY(l.AllowOnly({"at_s", "ambient", "sun_direction", "sun_irradiance"}));
    sim::LightingSchedule::Entry e;
    e.lighting.ambient = 0.03;
    core::Vec3 dir(0.35, 0.25, 0.9);
    double irradiance = 1.0;
    HOMING_TRY(l.Read("at_s", e.start_s));
    HOMING_TRY(l.Read("ambient", e.lighting.ambient));
    HOMING_TRY(l.Read("sun_direction", dir));
    HOMING_TRY(l.Read("sun_irradiance", irradiance));
    if (!(dir.norm() > 0)) return std::unexpected(l.ErrorAt("sun_direction", "must not be zero"));
    if (!(irradiance >= 0 && irradiance <= 100))
      return std::unexpected(l.ErrorAt("sun_irradiance", "must be in [0, 100] (1: the lab's sun)"));
    if (!(e.start_s >= 0 && e.start_s <= 1e6)) return std::unexpected(l.ErrorAt("at_s", "must be in [0, 1e6] s"));
    if (irradiance > 0) e.lighting.suns.push_back({dir.normalized(), irradiance, true});
    if (auto ok = e.lighting.Validate(); !ok) return std::unexpected(l.ErrorAtField(ok.error()));
    if (!schedule.entries.empty() && e.start_s <= schedule.entries.back().start_s) {
      return std::unexpected(l.ErrorAt("at_s", "lighting entries must be in increasing time"));
    }
    schedule.entries.push_back(e);
  }
  return {};
}

}  // namespace homing::scenarios
