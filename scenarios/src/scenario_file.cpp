#include "homing/scenarios/scenario_file.hpp"

#include "homing/core/pose_perturbation.hpp"
#include "homing/tracker/modality_registry.hpp"

#include "homing_try.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "homing/scenarios/yaml_fields.hpp"
#include "nn_drive_file.hpp"
#include "rover_scenario_file.hpp"
#include "target_file.hpp"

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

namespace {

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
  std::vector<double> pp;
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

// initial_error: {translation_pct, rotation_deg, seed}: the first pose given to the tracker;
// where the kind has one, its Monte Carlo: {monte_carlo_starts, converge_within_frames,
// coarse_prior: {range_pct, attitude_deg, anywhere_in_image, seed}}.
std::expected<void, core::InputError> ReadInitialError(const YamlFields& root, core::InitialPoseError& e,
                                                       OpenLoopConfig* monte_carlo = nullptr) {
  auto f = root.Child("initial_error");
  if (!f) return std::unexpected(f.error());
  if (monte_carlo != nullptr) {
    HOMING_TRY(f->AllowOnly(
        {"translation_pct", "rotation_deg", "seed", "monte_carlo_starts", "converge_within_frames", "coarse_prior"}));
    HOMING_TRY(ReadCoarsePrior(*f, monte_carlo->coarse_prior));
    HOMING_TRY(f->Read("monte_carlo_starts", monte_carlo->monte_carlo_starts));
    HOMING_TRY(f->Read("converge_within_frames", monte_carlo->converge_within_frames));
    if (monte_carlo->monte_carlo_starts < 0 || monte_carlo->monte_carlo_starts > 10000)
      return std::unexpected(f->ErrorAt("monte_carlo_starts", "must be in [0, 10000]"));
    if (monte_carlo->converge_within_frames < 1 || monte_carlo->converge_within_frames > 2000)
      return std::unexpected(f->ErrorAt("converge_within_frames", "must be in [1, 2000]"));
  } else {
    HOMING_TRY(f->AllowOnly({"translation_pct", "rotation_deg", "seed"}));
  }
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
  std::vector<std::string> names;
  for (const core::OptionField& field : entry.fields) names.push_back(field.name);
  HOMING_TRY(f->AllowOnly(names));
  for (const core::OptionField& field : entry.fields) {
    const Range range{field.min, field.max, field.unit};
    double value = field.default_value;
    if (field.type == core::OptionType::kBoolean) {
      bool b = value != 0.0;
      HOMING_TRY(f->Read(field.name, b));
      value = b ? 1.0 : 0.0;
    } else if (field.type == core::OptionType::kInteger) {
      int i = static_cast<int>(value);
      HOMING_TRY(f->Read(field.name, i, range));
      value = i;
    } else {
      HOMING_TRY(f->Read(field.name, value, range));
    }
    if (value != field.default_value) values[field.name] = value;
  }
  return {};
}

// tracker: {constant_velocity, pyramid_levels[, modalities, <modality>: {...} for each registered one]}.
std::expected<void, core::InputError> ReadLargeMotionOptions(
    const YamlFields& root, bool& constant_velocity, int& pyramid_levels,
    std::vector<std::string>* modalities = nullptr,
    std::map<std::string, core::OptionValues, std::less<>>* options = nullptr) {
  auto tracker = root.Child("tracker");
  if (!tracker) return std::unexpected(tracker.error());
  if (modalities != nullptr) {
    const auto& registry = tracker::ModalityRegistry::Global();
    std::vector<std::string> allowed{"constant_velocity", "pyramid_levels", "modalities"};
    for (const std::string& name : registry.Names()) allowed.push_back(name);
    HOMING_TRY(tracker->AllowOnly(allowed));
    HOMING_TRY(ReadModalities(*tracker, *modalities));
    for (const std::string& name : registry.Names()) {
      core::OptionValues values;
      HOMING_TRY(ReadModalityOptions(*tracker, *registry.Find(name), values));
      if (!values.empty()) (*options)[name] = std::move(values);
    }
  } else {
    HOMING_TRY(tracker->AllowOnly({"constant_velocity", "pyramid_levels"}));
  }
  HOMING_TRY(tracker->Read("constant_velocity", constant_velocity));
  HOMING_TRY(tracker->Read("pyramid_levels", pyramid_levels));
  return {};
}

// render: {supersampling, read_noise_electrons, shot_noise[, mli_roughness][, distortion,
// defocus_sigma_px, motion_blur_px, motion_blur_angle_deg]}.
std::expected<void, core::InputError> ReadRender(const YamlFields& root, int& supersampling,
                                                 double& read_noise_electrons, bool& shot_noise, double* mli_roughness,
                                                 ImperfectCamera* imperfect = nullptr) {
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

std::expected<PointApproachConfig, core::InputError> ParsePointApproach(const YamlFields& root) {
  PointApproachConfig c;
  HOMING_TRY(root.AllowOnly(
      {"kind", "name", "seed", "monte_carlo_runs", "camera", "target", "approach", "odometry", "tracker"}));
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSeed(root, c.seed));
  HOMING_TRY(root.Read("monte_carlo_runs", c.monte_carlo_runs));

  auto camera = root.Child("camera");
  if (!camera) return std::unexpected(camera.error());
  HOMING_TRY(camera->AllowOnly({"width_px", "height_px", "focal_length_m", "pixel_size_m", "radial_k1", "baseline_m",
                                "mast_height_m", "pixel_noise_px"}));
  HOMING_TRY(camera->Read("width_px", c.width_px));
  HOMING_TRY(camera->Read("height_px", c.height_px));
  HOMING_TRY(camera->Read("focal_length_m", c.focal_length_m));
  HOMING_TRY(camera->Read("pixel_size_m", c.pixel_size_m));
  HOMING_TRY(camera->Read("radial_k1", c.radial_k1));
  HOMING_TRY(camera->Read("baseline_m", c.baseline_m));
  HOMING_TRY(camera->Read("mast_height_m", c.mast_height_m));
  HOMING_TRY(camera->Read("pixel_noise_px", c.pixel_noise_px));

  auto target = root.Child("target");
  if (!target) return std::unexpected(target.error());
  HOMING_TRY(target->AllowOnly({"range_m", "bearing_deg", "height_m"}));
  HOMING_TRY(target->Read("range_m", c.target_range_m));
  HOMING_TRY(target->Read("bearing_deg", c.target_bearing_deg));
  HOMING_TRY(target->Read("height_m", c.target_height_m));

  auto approach = root.Child("approach");
  if (!approach) return std::unexpected(approach.error());
  HOMING_TRY(approach->AllowOnly(
      {"goal_distance_m", "tolerance_m", "step_fraction", "navigator_max_step_m", "pose_estimator_max_step_m"}));
  HOMING_TRY(approach->Read("goal_distance_m", c.goal_distance_m));
  HOMING_TRY(approach->Read("tolerance_m", c.goal_tolerance_m));
  HOMING_TRY(approach->Read("step_fraction", c.step_fraction));
  HOMING_TRY(approach->Read("navigator_max_step_m", c.navigator_max_step_m));
  HOMING_TRY(approach->Read("pose_estimator_max_step_m", c.pose_estimator_max_step_m));

  auto odometry = root.Child("odometry");
  if (!odometry) return std::unexpected(odometry.error());
  HOMING_TRY(odometry->AllowOnly({"slip_mean", "slip_sigma", "heading_sigma_deg"}));
  HOMING_TRY(odometry->Read("slip_mean", c.slip_mean));
  HOMING_TRY(odometry->Read("slip_sigma", c.slip_sigma));
  HOMING_TRY(odometry->Read("heading_sigma_deg", c.heading_sigma_deg));

  auto tracker = root.Child("tracker");
  if (!tracker) return std::unexpected(tracker.error());
  HOMING_TRY(tracker->AllowOnly({"max_lost_updates", "distance_tolerance_sigma"}));
  HOMING_TRY(tracker->Read("max_lost_updates", c.max_lost_updates));
  HOMING_TRY(tracker->Read("distance_tolerance_sigma", c.distance_tolerance_sigma));

  if (auto ok = c.Validate(); !ok) {
    // Validate() names the field path first ("camera.baseline_m must be ..."): point at it.
    const std::string msg = ok.error();
    const std::string path = msg.substr(0, msg.find(' '));
    const auto dot = path.find('.');
    core::InputError e = root.ErrorAt(dot == std::string::npos ? path : path.substr(0, dot), msg);
    if (dot != std::string::npos) {
      if (auto child = root.Child(path.substr(0, dot)); child) e = child->ErrorAt(path.substr(dot + 1), msg);
    }
    e.message = msg.substr(msg.find(' ') + 1);
    return std::unexpected(e);
  }
  return c;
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
    if (auto ok = e.lighting.Validate(); !ok) return std::unexpected(l.ErrorAt("ambient", ok.error()));
    if (!schedule.entries.empty() && e.start_s <= schedule.entries.back().start_s) {
      return std::unexpected(l.ErrorAt("at_s", "lighting entries must be in increasing time"));
    }
    schedule.entries.push_back(e);
  }
  return {};
}

std::expected<OpenLoopConfig, core::InputError> ParseOpenLoop(const YamlFields& root) {
  OpenLoopConfig c;
  HOMING_TRY(root.AllowOnly({"kind", "name", "seed", "configuration", "rate_hz", "speed_m_s", "trajectory", "target",
                             "render", "max_frames", "initial_error", "calibration_error", "lighting",
                             "switch_models_on_light_change", "tracker", "camera"}));
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSeed(root, c.seed));
  HOMING_TRY(root.Read("configuration", c.configuration));
  HOMING_TRY(root.Read("rate_hz", c.rate_hz));
  HOMING_TRY(root.Read("speed_m_s", c.speed_m_s));
  HOMING_TRY(root.Read("max_frames", c.max_frames));
  HOMING_TRY(ReadInitialError(root, c.initial_error, &c));
  HOMING_TRY(root.Read("switch_models_on_light_change", c.switch_models_on_light_change));
  HOMING_TRY(ReadLargeMotionOptions(root, c.constant_velocity, c.pyramid_levels, &c.modalities, &c.modality_options));
  std::string camera;
  HOMING_TRY(root.Read("camera", camera));
  if (!camera.empty()) {
    c.camera_file = Resolve(root, camera);
    if (std::error_code ec; !std::filesystem::is_regular_file(c.camera_file, ec))
      return std::unexpected(root.ErrorAt("camera", fmt::format("'{}' does not exist", c.camera_file.string())));
  }
  auto traj = root.Child("trajectory");
  if (!traj) return std::unexpected(traj.error());
  HOMING_TRY(traj->AllowOnly({"start_distance_m", "flyaround_distance_m", "final_distance_m", "approach_angle_deg"}));
  HOMING_TRY(traj->Read("start_distance_m", c.start_distance_m));
  HOMING_TRY(traj->Read("flyaround_distance_m", c.flyaround_distance_m));
  HOMING_TRY(traj->Read("final_distance_m", c.final_distance_m));
  HOMING_TRY(traj->Read("approach_angle_deg", c.approach_angle_deg));
  HOMING_TRY(ReadTarget(root, c.target));
  HOMING_TRY(
      ReadRender(root, c.supersampling, c.read_noise_electrons, c.shot_noise, &c.mli_roughness, &c.imperfect_camera));
  HOMING_TRY(ParseLighting(root, c.lighting));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ValidationError(ok.error()));
  return c;
}

std::expected<TranslationSweepConfig, core::InputError> ParseTranslationSweep(const YamlFields& root) {
  TranslationSweepConfig c;
  HOMING_TRY(root.AllowOnly({"kind", "name", "seed", "configurations", "distances_m", "axes", "rate_hz", "travel_px",
                             "max_speed_px", "resolution_px", "tracker", "render", "initial_error", "target"}));
  HOMING_TRY(ReadTarget(root, c.target));
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSeed(root, c.seed));
  HOMING_TRY(ReadInitialError(root, c.initial_error));
  HOMING_TRY(root.Read("configurations", c.configurations));
  HOMING_TRY(root.Read("distances_m", c.distances_m));
  HOMING_TRY(root.Read("axes", c.axes));
  HOMING_TRY(root.Read("rate_hz", c.rate_hz));
  HOMING_TRY(root.Read("travel_px", c.travel_px));
  HOMING_TRY(root.Read("max_speed_px", c.max_speed_px));
  HOMING_TRY(root.Read("resolution_px", c.resolution_px));
  HOMING_TRY(ReadLargeMotionOptions(root, c.constant_velocity, c.pyramid_levels));
  HOMING_TRY(ReadRender(root, c.supersampling, c.read_noise_electrons, c.shot_noise, nullptr));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ValidationError(ok.error()));
  return c;
}

// Paths in a scenario are relative to the scenario file's folder.

std::expected<SequenceConfig, core::InputError> ParseSequence(const YamlFields& root) {
  SequenceConfig c;
  HOMING_TRY(root.AllowOnly({"kind", "name", "images", "camera", "models", "initial_pose", "ground_truth", "mesh",
                             "first_frame", "max_frames", "rate_hz", "tracker", "initial_error"}));
  HOMING_TRY(root.Read("name", c.name));
  std::string images, camera, initial_pose, ground_truth, mesh;
  HOMING_TRY(root.Read("images", images));
  HOMING_TRY(root.Read("camera", camera));
  HOMING_TRY(root.Read("initial_pose", initial_pose));
  HOMING_TRY(root.Read("ground_truth", ground_truth));
  HOMING_TRY(root.Read("mesh", mesh));
  HOMING_TRY(root.Read("first_frame", c.first_frame));
  HOMING_TRY(root.Read("max_frames", c.max_frames));
  HOMING_TRY(root.Read("rate_hz", c.rate_hz));
  std::error_code ec;
  auto require_file = [&](const char* key, const std::string& value,
                          std::filesystem::path& out) -> std::expected<void, core::InputError> {
    if (value.empty()) return std::unexpected(root.ErrorAt(key, "required", true));
    out = Resolve(root, value);
    if (!root.FileExists(out))
      return std::unexpected(root.ErrorAt(key, fmt::format("'{}' does not exist", out.string())));
    return {};
  };
  if (images.empty())
    return std::unexpected(root.ErrorAt("images", "required (a printf pattern, a folder or a video)"));
  c.images = Resolve(root, images).string();
  HOMING_TRY(require_file("camera", camera, c.camera));
  HOMING_TRY(require_file("initial_pose", initial_pose, c.initial_pose));
  if (!mesh.empty()) HOMING_TRY(require_file("mesh", mesh, c.mesh));
  if (!ground_truth.empty()) c.ground_truth = Resolve(root, ground_truth).string();
  HOMING_TRY(ReadModelBands(root, c.models));
  if (c.models.empty()) return std::unexpected(root.ErrorAt("models", "at least one model: [{cao: file.cao}]"));
  HOMING_TRY(ReadLargeMotionOptions(root, c.constant_velocity, c.pyramid_levels));
  HOMING_TRY(ReadInitialError(root, c.initial_error));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ValidationError(ok.error()));
  return c;
}

std::expected<ClosedLoopConfig, core::InputError> ParseClosedLoop(const YamlFields& root) {
  ClosedLoopConfig c;
  HOMING_TRY(root.AllowOnly({"kind",
                             "name",
                             "seed",
                             "law",
                             "lambda",
                             "rate_hz",
                             "start_distance_m",
                             "approach_angle_deg",
                             "start_offset_deg",
                             "flyaround_distance_m",
                             "final_distance_m",
                             "max_speed_space_m_s",
                             "max_rotation_deg_s",
                             "max_time_s",
                             "lab",
                             "render",
                             "lighting",
                             "initial_error",
                             "calibration_error",
                             "target"}));
  HOMING_TRY(ReadTarget(root, c.target));
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSeed(root, c.seed));
  HOMING_TRY(ReadInitialError(root, c.initial_error));
  HOMING_TRY(root.Read("law", c.law));
  HOMING_TRY(root.Read("lambda", c.lambda));
  HOMING_TRY(root.Read("rate_hz", c.rate_hz));
  HOMING_TRY(root.Read("start_distance_m", c.start_distance_m));
  HOMING_TRY(root.Read("approach_angle_deg", c.approach_angle_deg));
  HOMING_TRY(root.Read("start_offset_deg", c.start_offset_deg));
  HOMING_TRY(root.Read("flyaround_distance_m", c.flyaround_distance_m));
  HOMING_TRY(root.Read("final_distance_m", c.final_distance_m));
  HOMING_TRY(root.Read("max_speed_space_m_s", c.max_speed_space_m_s));
  HOMING_TRY(root.Read("max_rotation_deg_s", c.max_rotation_deg_s));
  HOMING_TRY(root.Read("max_time_s", c.max_time_s));
  auto lab = root.Child("lab");
  if (!lab) return std::unexpected(lab.error());
  HOMING_TRY(lab->AllowOnly({"rail_length_m", "mockup_position_m"}));
  HOMING_TRY(lab->Read("rail_length_m", c.rail_length_m));
  HOMING_TRY(lab->Read("mockup_position_m", c.mockup_position_m));
  if (!(c.rail_length_m > 0 && c.rail_length_m <= 10.0))
    return std::unexpected(lab->ErrorAt("rail_length_m", "must be in (0, 10] m"));
  if (!c.mockup_position_m.allFinite())
    return std::unexpected(lab->ErrorAt("mockup_position_m", "must be three finite numbers"));
  HOMING_TRY(ReadRender(root, c.supersampling, c.read_noise_electrons, c.shot_noise, nullptr, &c.imperfect_camera));
  HOMING_TRY(ParseLighting(root, c.lighting));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ValidationError(ok.error()));
  return c;
}

}  // namespace

namespace {

template <typename Config>
using Parser = std::expected<Config, core::InputError> (*)(const YamlFields&);

// Each kind's parser, as a Scenario.
template <typename Config>
std::expected<Scenario, core::InputError> As(Parser<Config> parse, const YamlFields& root) {
  auto c = parse(root);
  if (!c) return std::unexpected(c.error());
  return Scenario{std::move(*c)};
}

struct KindParser {
  const char* kind;
  std::expected<Scenario, core::InputError> (*parse)(const YamlFields&);
};

constexpr KindParser kKinds[] = {
    {"closed_loop", [](const YamlFields& r) { return As<ClosedLoopConfig>(ParseClosedLoop, r); }},
    {"open_loop", [](const YamlFields& r) { return As<OpenLoopConfig>(ParseOpenLoop, r); }},
    {"translation_sweep", [](const YamlFields& r) { return As<TranslationSweepConfig>(ParseTranslationSweep, r); }},
    {"sequence", [](const YamlFields& r) { return As<SequenceConfig>(ParseSequence, r); }},
    {"point_approach", [](const YamlFields& r) { return As<PointApproachConfig>(ParsePointApproach, r); }},
    {"rover", [](const YamlFields& r) { return As<RoverCampaignConfig>(ParseRoverCampaign, r); }},
    {"rover_slopes", [](const YamlFields& r) { return As<RoverSlopesConfig>(ParseRoverSlopes, r); }},
    {"rover_drive", [](const YamlFields& r) { return As<RoverDriveConfig>(ParseRoverDrive, r); }},
    {"rover_images", [](const YamlFields& r) { return As<RoverImagesConfig>(ParseRoverImages, r); }},
    {"vo_images", [](const YamlFields& r) { return As<VoImagesConfig>(ParseVoImages, r); }},
    {"nn_tracker", [](const YamlFields& r) { return As<NnDriveConfig>(ParseNnDrive, r); }},
};

std::string KindList() {
  std::string list;
  for (const KindParser& k : kKinds) list += (list.empty() ? "" : ", ") + std::string(k.kind);
  return list;
}

}  // namespace

std::expected<LoadedScenario, core::InputError> LoadScenarioFields(const YamlFields& root) {
  std::string kind;
  if (auto ok = root.Read("kind", kind); !ok) return std::unexpected(ok.error());
  if (kind.empty()) return std::unexpected(root.ErrorAt("kind", "missing (one of: " + KindList() + ")"));
  for (const KindParser& k : kKinds) {
    if (kind != k.kind) continue;
    auto scenario = k.parse(root);
    if (!scenario) return std::unexpected(scenario.error());
    return LoadedScenario{std::move(*scenario), root.log()};
  }
  return std::unexpected(root.ErrorAt("kind", fmt::format("unknown kind '{}' (one of: {})", kind, KindList())));
}

std::vector<std::string> ScenarioKinds() {
  std::vector<std::string> kinds;
  for (const KindParser& k : kKinds) kinds.push_back(k.kind);
  return kinds;
}

std::expected<LoadedScenario, core::InputError> LoadScenarioFile(const std::filesystem::path& file,
                                                                 const std::filesystem::path& relative_to) {
  auto root = LoadYamlFile(file, relative_to);
  if (!root) return std::unexpected(root.error());
  return LoadScenarioFields(*root);
}

std::expected<LoadedScenario, core::InputError> LoadScenarioText(const std::string& text,
                                                                 const std::filesystem::path& name,
                                                                 const std::filesystem::path& relative_to) {
  auto root = LoadYamlText(text, name, relative_to);
  if (!root) return std::unexpected(root.error());
  return LoadScenarioFields(*root);
}

std::expected<Scenario, core::InputError> LoadScenario(const std::filesystem::path& file,
                                                       const std::filesystem::path& relative_to) {
  auto loaded = LoadScenarioFile(file, relative_to);
  if (!loaded) return std::unexpected(loaded.error());
  return std::move(loaded->scenario);
}

namespace {

// What a kind cannot do without (a user's files, the slopes' terrain list): placeholders
// that `--print-defaults` reads, without looking for the files, and marks "required".
struct RequiredPlaceholder {
  std::string_view kind, yaml;
};
constexpr RequiredPlaceholder kRequired[] = {
    {"sequence",
     "images: \"frames/%04d.png\"\ncamera: \"camera.xml\"\ninitial_pose: \"start.pos\"\n"
     "models: [{cao: \"model.cao\"}]\n"},
    {"rover_images",
     "left: \"left/%04d.png\"\nright: \"right/%04d.png\"\n"
     "calibration: {left: \"left.cahvor\", right: \"right.cahvor\"}\ndesignation: {pixel: [512, 384]}\n"},
    {"vo_images",
     "left: \"left/%04d.png\"\nright: \"right/%04d.png\"\n"
     "calibration: {left: \"left.cahvor\", right: \"right.cahvor\"}\n"},
    {"rover_slopes", "terrains: [{terrain: \"flat\"}]\n"},
};

}  // namespace

std::expected<std::string, core::InputError> DefaultsYaml(const std::string& kind) {
  std::string text = fmt::format("kind: \"{}\"\n", kind);
  for (const auto& r : kRequired)
    if (r.kind == kind) text += r.yaml;
  auto root = LoadYamlText(text, "<defaults of " + kind + ">");
  if (!root) return std::unexpected(root.error());
  root->SetCheckFiles(false);
  auto loaded = LoadScenarioFields(*root);
  if (!loaded) return std::unexpected(loaded.error());
  for (FieldRead& f : loaded->fields) {
    if (!f.given || f.path == "kind") continue;  // a placeholder: the only fields given
    f.range = f.range.empty() ? "required (e.g. this)" : "required (e.g. this); " + f.range;
  }
  return FieldLogYaml(loaded->fields, true);
}

LoadedScenario DefaultLoadedScenario() {
  // The closed loop's own defaults are seed 004 IV.E's strong-light run (strong_light.yaml).
  auto loaded = LoadScenarioText("kind: closed_loop\nname: default_closed_loop_rendezvous\n", "<built-in default>");
  return std::move(*loaded);  // the built-in text parses (tested)
}

Scenario DefaultScenario() { return DefaultLoadedScenario().scenario; }

}  // namespace homing::scenarios
