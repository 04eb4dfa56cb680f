#include "homing/scenarios/rover_scenario_file.hpp"

#include "homing/scenarios/homing_try.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace homing::scenarios {
namespace {

std::expected<void, core::InputError> ReadRock(const YamlFields& f, sim::RockPlacement& r) {
  HOMING_TRY(f.AllowOnly({"x_m", "y_m", "yaw_deg", "radii_m", "bumpiness", "sink_fraction", "seed"}));
  double yaw_deg = 0.0;
  int seed = 1;
  HOMING_TRY(f.Read("x_m", r.x_m));
  HOMING_TRY(f.Read("y_m", r.y_m));
  HOMING_TRY(f.Read("yaw_deg", yaw_deg));
  HOMING_TRY(f.Read("radii_m", r.rock.radii_m));
  HOMING_TRY(f.Read("bumpiness", r.rock.bumpiness));
  HOMING_TRY(f.Read("sink_fraction", r.sink_fraction));
  HOMING_TRY(f.Read("seed", seed));
  r.yaw_rad = yaw_deg * core::kDeg;
  r.rock.seed = static_cast<std::uint64_t>(std::max(seed, 0));
  return {};
}

std::expected<void, core::InputError> ReadWorld(const YamlFields& root, sim::RoverWorldParams& w) {
  auto world = root.Child("world");
  if (!world) return std::unexpected(world.error());
  HOMING_TRY(world->AllowOnly({"terrain", "size_m", "cell_m", "slope_deg", "undulation_m", "terrain_seed",
                               "sun_elevation_deg", "sun_azimuth_deg", "ambient", "rocks"}));
  std::string terrain = std::string(models::ToString(w.terrain.type));
  HOMING_TRY(world->Read("terrain", terrain));
  auto type = models::ParseTerrainType(terrain);
  if (!type) return std::unexpected(world->ErrorAt("terrain", type.error()));
  w.terrain.type = *type;
  int seed = static_cast<int>(w.terrain.seed);
  HOMING_TRY(world->Read("size_m", w.terrain.size_m));
  HOMING_TRY(world->Read("cell_m", w.terrain.cell_m));
  HOMING_TRY(world->Read("slope_deg", w.terrain.slope_deg));
  HOMING_TRY(world->Read("undulation_m", w.terrain.undulation_m));
  HOMING_TRY(world->Read("terrain_seed", seed));
  w.terrain.seed = static_cast<std::uint64_t>(std::max(seed, 0));
  HOMING_TRY(world->Read("sun_elevation_deg", w.sun_elevation_deg));
  HOMING_TRY(world->Read("sun_azimuth_deg", w.sun_azimuth_deg));
  HOMING_TRY(world->Read("ambient", w.ambient));
  auto rocks = world->Items("rocks");
  if (!rocks) return std::unexpected(rocks.error());
  if (!rocks->empty()) w.rocks.clear();
  for (const auto& r : *rocks) {
    sim::RockPlacement p;
    HOMING_TRY(ReadRock(r, p));
    w.rocks.push_back(p);
  }
  if (auto ok = w.Validate(); !ok) return std::unexpected(world->ErrorAtField(ok.error()));
  return {};
}

std::expected<void, core::InputError> ReadNavcam(const YamlFields& root, NavcamConfig& n) {
  auto cam = root.Child("navcam");
  if (!cam) return std::unexpected(cam.error());
  HOMING_TRY(cam->AllowOnly({"width_px", "height_px", "focal_length_m", "pixel_size_m", "radial_k1", "baseline_m",
                             "mast_height_m", "misalignment_deg", "supersampling", "read_noise_electrons", "bit_depth",
                             "subframe_exposure", "exposure_subframe_px", "exposure_target_fraction",
                             "electrons_per_radiance"}));
  HOMING_TRY(cam->Read("width_px", n.width_px));
  HOMING_TRY(cam->Read("height_px", n.height_px));
  HOMING_TRY(cam->Read("focal_length_m", n.focal_length_m));
  HOMING_TRY(cam->Read("pixel_size_m", n.pixel_size_m));
  HOMING_TRY(cam->Read("radial_k1", n.radial_k1));
  HOMING_TRY(cam->Read("baseline_m", n.baseline_m));
  HOMING_TRY(cam->Read("mast_height_m", n.mast_height_m));
  HOMING_TRY(cam->Read("misalignment_deg", n.misalignment_deg));
  HOMING_TRY(cam->Read("supersampling", n.supersampling));
  HOMING_TRY(cam->Read("read_noise_electrons", n.read_noise_electrons));
  HOMING_TRY(cam->Read("bit_depth", n.bit_depth));
  HOMING_TRY(cam->Read("subframe_exposure", n.subframe_exposure));
  HOMING_TRY(cam->Read("exposure_subframe_px", n.exposure_subframe_px));
  HOMING_TRY(cam->Read("exposure_target_fraction", n.exposure_target_fraction));
  HOMING_TRY(cam->Read("electrons_per_radiance", n.electrons_per_radiance));
  if (n.bit_depth != 8 && n.bit_depth != 12) return std::unexpected(cam->ErrorAt("bit_depth", "must be 8 or 12"));
  if (n.exposure_subframe_px < 11 || n.exposure_subframe_px > 1024)
    return std::unexpected(cam->ErrorAt("exposure_subframe_px", "must be in [11, 1024]"));
  if (!(n.exposure_target_fraction > 0.02 && n.exposure_target_fraction < 0.95))
    return std::unexpected(cam->ErrorAt("exposure_target_fraction", "must be in (0.02, 0.95)"));
  if (!(n.electrons_per_radiance > 0.0 && n.electrons_per_radiance < 1e9))
    return std::unexpected(cam->ErrorAt("electrons_per_radiance", "must be in (0, 1e9)"));
  return {};
}

// peers: [{name, type: csrt | kcf | a registered type, box_px, tuned}]
std::expected<void, core::InputError> ReadPeers(const YamlFields& root, std::vector<RoverPeerConfig>& out) {
  auto items = root.Items("peers");
  if (!items) return std::unexpected(items.error());
  for (const auto& t : *items) {
    HOMING_TRY(t.AllowOnly({"name", "type", "box_px", "tuned"}));
    RoverPeerConfig p;
    HOMING_TRY(t.Read("name", p.name));
    HOMING_TRY(t.Read("type", p.type));
    HOMING_TRY(t.Read("box_px", p.box_px));
    HOMING_TRY(t.Read("tuned", p.tuned));
    if (p.name.empty()) return std::unexpected(t.ErrorAt("name", "missing", true));
    if (!IsRoverPeerType(p.type)) {
      return std::unexpected(
          t.ErrorAt("type", fmt::format("unknown peer '{}' (one of: {})", p.type, fmt::join(RoverPeerTypes(), ", "))));
    }
    if (p.box_px < 5 || p.box_px > 201) return std::unexpected(t.ErrorAt("box_px", "must be in [5, 201]"));
    out.push_back(p);
  }
  return {};
}

// faults: [{kind: left_dropout | right_dropout | occlusion | cloud, stops: [first, last], sun_fraction}]
std::expected<void, core::InputError> ReadFaults(const YamlFields& root, std::vector<RoverFault>& out) {
  auto items = root.Items("faults");
  if (!items) return std::unexpected(items.error());
  for (const auto& t : *items) {
    HOMING_TRY(t.AllowOnly({"kind", "stops", "sun_fraction"}));
    RoverFault f;
    std::string kind;
    HOMING_TRY(t.Read("kind", kind));
    bool known = false;
    for (auto k : {RoverFault::Kind::kLeftDropout, RoverFault::Kind::kRightDropout, RoverFault::Kind::kOcclusion,
                   RoverFault::Kind::kCloud})
      if (kind == ToString(k)) f.kind = k, known = true;
    if (!known) {
      return std::unexpected(t.ErrorAt(
          "kind", fmt::format("unknown fault '{}' (one of: left_dropout, right_dropout, occlusion, cloud)", kind),
          kind.empty()));
    }
    std::vector<double> stops;
    HOMING_TRY(t.Read("stops", stops));
    if (stops.size() != 2 || stops[0] != std::floor(stops[0]) || stops[1] != std::floor(stops[1]) || stops[0] < 0 ||
        stops[1] < stops[0] || stops[1] > 400) {
      return std::unexpected(t.ErrorAt("stops", "must be [first, last], whole stops with 0 <= first <= last <= 400"));
    }
    f.first_stop = static_cast<int>(stops[0]), f.last_stop = static_cast<int>(stops[1]);
    HOMING_TRY(t.Read("sun_fraction", f.sun_fraction));
    if (!(f.sun_fraction >= 0.0 && f.sun_fraction <= 1.0))
      return std::unexpected(t.ErrorAt("sun_fraction", "must be in [0, 1]"));
    out.push_back(f);
  }
  return {};
}

std::expected<void, core::InputError> ReadMotion(const YamlFields& root, RoverConfig& c) {
  auto motion = root.Child("motion");
  if (!motion) return std::unexpected(motion.error());
  HOMING_TRY(motion->AllowOnly({"type", "start_distance_m", "end_distance_m", "step_fraction", "arc_deg", "step_deg",
                                "skips", "slip_mean", "slip_sigma", "heading_sigma_deg"}));
  std::string type = "straight";
  HOMING_TRY(motion->Read("type", type));
  if (type == "crab") {
    c.motion = RoverMotion::kCrab;
  } else if (type == "turn_in_place") {
    c.motion = RoverMotion::kTurnInPlace;
  } else if (type != "straight") {
    return std::unexpected(
        motion->ErrorAt("type", fmt::format("unknown motion '{}' (one of: straight, crab, turn_in_place)", type)));
  }
  HOMING_TRY(motion->Read("start_distance_m", c.start_distance_m));
  HOMING_TRY(motion->Read("end_distance_m", c.end_distance_m));
  HOMING_TRY(motion->Read("step_fraction", c.step_fraction));
  HOMING_TRY(motion->Read("arc_deg", c.arc_deg));
  HOMING_TRY(motion->Read("step_deg", c.step_deg));
  std::vector<double> skips;
  HOMING_TRY(motion->Read("skips", skips));
  if (!skips.empty()) c.skips.assign(skips.begin(), skips.end());
  for (double s : skips)
    if (s != std::floor(s)) return std::unexpected(motion->ErrorAt("skips", "must be whole numbers"));
  HOMING_TRY(motion->Read("slip_mean", c.slip_mean));
  HOMING_TRY(motion->Read("slip_sigma", c.slip_sigma));
  HOMING_TRY(motion->Read("heading_sigma_deg", c.heading_sigma_deg));
  return {};
}

// vo_cameras: navcams | hazcams, and hazcam: {...} (the body-fixed pair VO may run on).
std::expected<void, core::InputError> ReadVoCameras(const YamlFields& root, RoverConfig& c) {
  std::string cameras(ToString(c.vo_cameras));
  HOMING_TRY(root.Read("vo_cameras", cameras));
  if (cameras != "navcams" && cameras != "hazcams")
    return std::unexpected(
        root.ErrorAt("vo_cameras", fmt::format("unknown cameras '{}' (one of: navcams, hazcams)", cameras)));
  c.vo_cameras = cameras == "hazcams" ? RoverConfig::VoCameras::kHazcams : RoverConfig::VoCameras::kNavcams;
  HOMING_TRY(root.Read("vo_step_m", c.vo_step_m));
  if (!(c.vo_step_m >= 0.0 && c.vo_step_m <= 10.0))
    return std::unexpected(root.ErrorAt("vo_step_m", fmt::format("must be in [0, 10] (got {})", c.vo_step_m)));
  auto h = root.Child("hazcam");
  if (!h) return std::unexpected(h.error());
  HazcamConfig& hc = c.hazcam;
  HOMING_TRY(h->AllowOnly({"width_px", "height_px", "hfov_deg", "baseline_m", "forward_m", "height_m", "tilt_deg"}));
  HOMING_TRY(h->Read("width_px", hc.width_px));
  HOMING_TRY(h->Read("height_px", hc.height_px));
  for (auto [key, v] : {std::pair{"hfov_deg", &hc.hfov_deg},
                        {"baseline_m", &hc.baseline_m},
                        {"forward_m", &hc.forward_m},
                        {"height_m", &hc.height_m},
                        {"tilt_deg", &hc.tilt_deg}})
    HOMING_TRY(h->Read(key, *v));
  if (auto ok = hc.Validate(); !ok) return std::unexpected(h->ErrorAtField(ok.error()));
  return {};
}

// pose_estimator: wheels | wheels_imu | vo, and vo: {...} (tracker/vo/visual_odometry.hpp).
std::expected<void, core::InputError> ReadPoseEstimator(const YamlFields& root, RoverConfig& c) {
  std::string name(ToString(c.pose_estimator));
  HOMING_TRY(root.Read("pose_estimator", name));
  using E = RoverConfig::PoseEstimator;
  bool known = false;
  for (E e : {E::kWheels, E::kWheelsImu, E::kVisualOdometry})
    if (name == ToString(e)) c.pose_estimator = e, known = true;
  if (!known)
    return std::unexpected(
        root.ErrorAt("pose_estimator", fmt::format("unknown estimator '{}' (one of: wheels, wheels_imu, vo)", name)));
  HOMING_TRY(ReadVoParams(root, c.vo));
  return ReadVoCameras(root, c);
}

}  // namespace

namespace {

// One tracker's fields over c (a listed tracker starts from the defaults of a configuration,
// a default one from itself).
std::expected<RoverTrackerConfig, core::InputError> ReadTracker(const YamlFields& t, RoverTrackerConfig c) {
  HOMING_TRY(
      t.AllowOnly({"name", "warp", "template_px", "search_px", "levels", "min_ncc_score", "min_stereo_score",
                   "max_back_match_px", "max_lost_updates", "affine_refinement", "subpixel", "subpixel_sigma_px"}));
  std::string warp(tracker::target::ToString(c.params.warp));
  HOMING_TRY(t.Read("name", c.name));
  HOMING_TRY(t.Read("warp", warp));
  auto mode = tracker::target::ParseTemplateWarpMode(warp);
  if (!mode) return std::unexpected(t.ErrorAt("warp", mode.error()));
  c.params.warp = *mode;
  HOMING_TRY(t.Read("template_px", c.params.template_px));
  HOMING_TRY(t.Read("search_px", c.params.ncc.search_px));
  HOMING_TRY(t.Read("levels", c.params.ncc.levels));
  HOMING_TRY(t.Read("min_ncc_score", c.params.min_ncc_score));
  HOMING_TRY(t.Read("min_stereo_score", c.params.min_stereo_score));
  HOMING_TRY(t.Read("max_back_match_px", c.params.max_back_match_px));
  HOMING_TRY(t.Read("max_lost_updates", c.params.point.state.max_lost_updates));
  HOMING_TRY(t.Read("affine_refinement", c.params.affine_refinement));
  std::string subpixel(tracker::target::ToString(c.params.ncc.subpixel));
  HOMING_TRY(t.Read("subpixel", subpixel));
  auto method = tracker::target::ParseSubpixel(subpixel);
  if (!method) return std::unexpected(t.ErrorAt("subpixel", method.error()));
  c.params.ncc.subpixel = *method;
  HOMING_TRY(t.Read("subpixel_sigma_px", c.params.ncc.subpixel_sigma_px));
  // Checked here as well as by Validate, so the message points at this field's line.
  if (!(c.params.ncc.subpixel_sigma_px >= 0.0 &&
        c.params.ncc.subpixel_sigma_px <= tracker::target::kMaxSubpixelSigmaPx)) {
    return std::unexpected(t.ErrorAt("subpixel_sigma_px", fmt::format("must be in [0, {}] px (0: unweighted)",
                                                                      tracker::target::kMaxSubpixelSigmaPx)));
  }
  if (c.name.empty()) return std::unexpected(t.ErrorAt("name", "missing", true));
  if (auto ok = c.params.Validate(); !ok) return std::unexpected(t.ErrorAtField(ok.error()));
  return c;
}

}  // namespace

// trackers: [{name, warp, template_px, search_px, levels, min_ncc_score, min_stereo_score,
//             max_back_match_px, max_lost_updates, affine_refinement, subpixel, subpixel_sigma_px}]
std::expected<void, core::InputError> ReadTrackers(const YamlFields& root, std::vector<RoverTrackerConfig>& out,
                                                   const std::vector<RoverTrackerConfig>& defaults) {
  auto items = root.Items("trackers");
  if (!items) return std::unexpected(items.error());
  const bool listed = !items->empty();
  for (std::size_t i = 0; i < (listed ? items->size() : defaults.size()); ++i) {
    auto c = listed ? ReadTracker((*items)[i], RoverTrackerConfig{})
                    : ReadTracker(root.DefaultItem("trackers", i), defaults[i]);
    if (!c) return std::unexpected(c.error());
    out.push_back(*c);
  }
  return {};
}

std::expected<void, core::InputError> ReadRoverWorld(const YamlFields& root, sim::RoverWorldParams& world) {
  return ReadWorld(root, world);
}

// vo: {...} (tracker/vo/visual_odometry.hpp); absent keys keep their defaults.
std::expected<void, core::InputError> ReadVoParams(const YamlFields& root, tracker::vo::VoParams& p) {
  auto vo = root.Child("vo");
  if (!vo) return std::unexpected(vo.error());
  HOMING_TRY(vo->AllowOnly({"points_per_block", "grid", "track_search_px", "min_track_score", "ransac_threshold_px",
                            "pixel_sigma_px", "min_inliers", "max_correction_m", "max_correction_deg", "max_sigma_m",
                            "max_sigma_deg", "stereo_min_score", "max_range_m", "stereo_min_range_m"}));
  HOMING_TRY(vo->Read("points_per_block", p.features.per_block));
  std::vector<double> grid;
  HOMING_TRY(vo->Read("grid", grid));
  if (!grid.empty()) {
    if (grid.size() != 2 || grid[0] != std::floor(grid[0]) || grid[1] != std::floor(grid[1]) || grid[0] < 1 ||
        grid[1] < 1 || grid[0] > 64 || grid[1] > 64)
      return std::unexpected(vo->ErrorAt("grid", "must be [columns, rows], whole numbers in 1..64"));
    p.features.grid_cols = static_cast<int>(grid[0]), p.features.grid_rows = static_cast<int>(grid[1]);
  }
  HOMING_TRY(vo->Read("track_search_px", p.track_search_px));
  HOMING_TRY(vo->Read("min_track_score", p.min_track_score));
  HOMING_TRY(vo->Read("ransac_threshold_px", p.ransac_threshold_px));
  HOMING_TRY(vo->Read("pixel_sigma_px", p.pixel_sigma_px));
  HOMING_TRY(vo->Read("min_inliers", p.min_inliers));
  HOMING_TRY(vo->Read("max_correction_m", p.max_correction_m));
  HOMING_TRY(vo->Read("max_correction_deg", p.max_correction_deg));
  HOMING_TRY(vo->Read("max_sigma_m", p.max_sigma_m));
  HOMING_TRY(vo->Read("max_sigma_deg", p.max_sigma_deg));
  HOMING_TRY(vo->Read("stereo_min_score", p.stereo.min_score));
  HOMING_TRY(vo->Read("max_range_m", p.stereo.max_range_m));
  HOMING_TRY(vo->Read("stereo_min_range_m", p.stereo.match.min_range_m));
  if (auto ok = p.Validate(); !ok) {
    // VoParams' nested fields to the file's keys (the rest are the same).
    core::InputError e = ok.error();
    for (const auto& [param, file_key] : {std::pair{"features.per_block", "points_per_block"},
                                          {"features.grid", "grid"},
                                          {"stereo.min_score", "stereo_min_score"},
                                          {"stereo.max_range_m", "max_range_m"},
                                          {"stereo.match.min_range_m", "stereo_min_range_m"},
                                          {"stereo.min_range_m", "stereo_min_range_m"}}) {
      if (e.field == param) e.field = file_key;
    }
    return std::unexpected(vo->ErrorAtField(e));
  }
  return {};
}

namespace {

// goal_tracker: the configuration the kind's goal judges, one of the trackers: a goal that
// names no configuration would judge nothing and pass.
std::expected<void, core::InputError> ReadGoalTracker(const YamlFields& root, RoverConfig& c) {
  HOMING_TRY(root.Read("goal_tracker", c.goal_tracker));
  std::string names;
  for (const auto& t : c.trackers) {
    if (t.name == c.goal_tracker) return {};
    names += (names.empty() ? "" : ", ") + t.name;
  }
  const bool given = std::ranges::count(root.Keys(), std::string("goal_tracker")) > 0;
  return std::unexpected(root.ErrorAt(
      given ? "goal_tracker" : "trackers",
      fmt::format("goal_tracker '{}' is not one of the trackers ({}): name the configuration the goal judges",
                  core::ShownInput(c.goal_tracker), names)));
}

// The fields every rover kind shares (rover_slopes adds its terrains).
// extra: the kind's own top-level key; default_trackers: the configurations without a
// trackers list.
std::expected<RoverConfig, core::InputError> ParseRoverFields(const YamlFields& root, const char* extra,
                                                              const std::vector<RoverTrackerConfig>& default_trackers) {
  RoverConfig c;
  c.world.rocks = {sim::RockPlacement{}};  // one large rock at the origin
  HOMING_TRY(root.AllowOnly({"kind", "name", "seed", "world", "navcam", "motion", "pose_estimator", "vo", "vo_cameras",
                             "hazcam", "vo_step_m", "targets", "trackers", "goal_tracker", "peers", "faults", extra}));
  HOMING_TRY(root.Read("name", c.name));
  int seed = 1;
  HOMING_TRY(root.Read("seed", seed));
  if (seed < 0) return std::unexpected(root.ErrorAt("seed", "must be >= 0"));
  c.seed = static_cast<std::uint64_t>(seed);
  HOMING_TRY(ReadWorld(root, c.world));
  HOMING_TRY(ReadNavcam(root, c.navcam));
  HOMING_TRY(ReadMotion(root, c));
  HOMING_TRY(ReadPoseEstimator(root, c));
  auto targets = root.Child("targets");
  if (!targets) return std::unexpected(targets.error());
  HOMING_TRY(targets->AllowOnly({"rock", "count", "boundary", "designation", "designation_sigma_m"}));
  std::string designation = "pixel";
  HOMING_TRY(targets->Read("designation", designation));
  if (designation == "site_point") {
    c.designation = RoverConfig::Designation::kSitePoint;
  } else if (designation != "pixel") {
    return std::unexpected(targets->ErrorAt(
        "designation", fmt::format("unknown designation '{}' (one of: pixel, site_point)", designation)));
  }
  HOMING_TRY(targets->Read("designation_sigma_m", c.designation_sigma_m));
  if (!(c.designation_sigma_m > 0.0 && c.designation_sigma_m < 1.0))
    return std::unexpected(targets->ErrorAt("designation_sigma_m", "must be in (0, 1) m"));
  HOMING_TRY(targets->Read("rock", c.target_rock));
  HOMING_TRY(targets->Read("count", c.targets));
  HOMING_TRY(targets->Read("boundary", c.boundary_targets));
  HOMING_TRY(ReadTrackers(root, c.trackers, default_trackers));
  HOMING_TRY(ReadPeers(root, c.peers));
  HOMING_TRY(ReadFaults(root, c.faults));
  HOMING_TRY(ReadGoalTracker(root, c));
  return c;
}

std::expected<void, core::InputError> ReadTerrains(const YamlFields& root, std::vector<SlopeTerrain>& out) {
  auto items = root.Items("terrains");
  if (!items) return std::unexpected(items.error());
  if (items->empty())
    return std::unexpected(root.ErrorAt(
        "terrains", "required: a list of {terrain, slope_deg, trials, slip_mean, slip_sigma} (seed 001 Table II)"));
  for (const auto& t : *items) {
    HOMING_TRY(t.AllowOnly({"terrain", "slope_deg", "trials", "slip_mean", "slip_sigma"}));
    SlopeTerrain s;
    std::string name;
    HOMING_TRY(t.Read("terrain", name));
    auto type = models::ParseTerrainType(name);
    if (!type) return std::unexpected(t.ErrorAt("terrain", type.error(), name.empty()));
    s.type = *type;
    HOMING_TRY(t.Read("slope_deg", s.slope_deg));
    HOMING_TRY(t.Read("trials", s.trials));
    HOMING_TRY(t.Read("slip_mean", s.slip_mean));
    HOMING_TRY(t.Read("slip_sigma", s.slip_sigma));
    if (s.trials < 1 || s.trials > 50) return std::unexpected(t.ErrorAt("trials", "must be in [1, 50]"));
    if (!(s.slip_mean >= 0.0 && s.slip_mean <= 1.0))
      return std::unexpected(t.ErrorAt("slip_mean", "must be in [0, 1]"));
    if (!(s.slip_sigma >= 0.0 && s.slip_sigma < 0.5))
      return std::unexpected(t.ErrorAt("slip_sigma", "must be in [0, 0.5)"));
    out.push_back(s);
  }
  return {};
}

}  // namespace

std::expected<RoverConfig, core::InputError> ParseRover(const YamlFields& root) {
  auto c = ParseRoverFields(root, "kind", DefaultRoverTrackers());
  if (!c) return c;
  if (auto ok = c->Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

std::expected<RoverSlopesConfig, core::InputError> ParseRoverSlopes(const YamlFields& root) {
  auto base = ParseRoverFields(root, "terrains", DefaultRoverTrackers());
  if (!base) return std::unexpected(base.error());
  RoverSlopesConfig c;
  c.name = base->name, c.base = *base;
  HOMING_TRY(ReadTerrains(root, c.terrains));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

// drive: {runs, start_bearing_deg, goal_distance_m, goal_tolerance_m, step_fraction, navigator_max_step_m, max_stops}
std::expected<RoverDriveConfig, core::InputError> ParseRoverDrive(const YamlFields& root) {
  auto base = ParseRoverFields(root, "drive", {FlownTracker()});
  if (!base) return std::unexpected(base.error());
  RoverDriveConfig c;
  c.name = base->name, c.base = *base;
  auto drive = root.Child("drive");
  if (!drive) return std::unexpected(drive.error());
  HOMING_TRY(drive->AllowOnly({"runs", "start_bearing_deg", "goal_distance_m", "goal_tolerance_m", "step_fraction",
                               "navigator_max_step_m", "max_stops"}));
  HOMING_TRY(drive->Read("runs", c.runs));
  HOMING_TRY(drive->Read("start_bearing_deg", c.start_bearing_deg));
  HOMING_TRY(drive->Read("goal_distance_m", c.goal_distance_m));
  HOMING_TRY(drive->Read("goal_tolerance_m", c.goal_tolerance_m));
  HOMING_TRY(drive->Read("step_fraction", c.step_fraction));
  HOMING_TRY(drive->Read("navigator_max_step_m", c.navigator_max_step_m));
  HOMING_TRY(drive->Read("max_stops", c.max_stops));
  if (!c.base.peers.empty() || !c.base.faults.empty())
    return std::unexpected(root.ErrorAt(c.base.peers.empty() ? "faults" : "peers", "not used by rover_drive"));
  if (c.base.vo_step_m > 0.0)  // its VO pairs are the stops' (rover and rover_slopes add pairs between them)
    return std::unexpected(root.ErrorAt("vo_step_m", "not used by rover_drive (VO pairs at its stops only)"));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

}  // namespace homing::scenarios
