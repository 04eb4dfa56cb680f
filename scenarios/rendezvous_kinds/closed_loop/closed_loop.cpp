#include "homing/scenarios/closed_loop.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "homing/arm/velocity_control.hpp"
#include "homing/arm/viper850.hpp"
#include "homing/core/atomic_file.hpp"
#include "homing/core/look_at.hpp"
#include "homing/core/so3.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/scenarios/arm_scene.hpp"
#include "homing/scenarios/lab_fixtures.hpp"
#include "homing/scenarios/overlay.hpp"
#include "homing/scenarios/rendezvous_world.hpp"
#include "homing/scenarios/run_summary.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/servo/approach_planner.hpp"
#include "homing/servo/servo_law.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::scenarios {
namespace {

using core::kDeg;
using core::SE3;
using core::Vec3;

}  // namespace

std::expected<void, core::InputError> ClosedLoopConfig::Validate() const {
  if (law != "2.5d" && law != "pbvs" && law != "ibvs")
    return std::unexpected(core::FieldError("law", fmt::format("must be 2.5d, pbvs or ibvs (got '{}')", law)));
  if (!(lambda > 0)) return std::unexpected(core::FieldError("lambda", "must be positive"));
  if (auto ok = imperfect_camera.Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = initial_error.Validate(); !ok) return std::unexpected(core::Within("initial_error", ok.error()));
  if (!(rate_hz > 0 && rate_hz <= 1000))
    return std::unexpected(core::FieldError("rate_hz", fmt::format("must be in (0, 1000] (got {})", rate_hz)));
  if (!(std::abs(approach_angle_deg) <= 180))
    return std::unexpected(
        core::FieldError("approach_angle_deg", fmt::format("must be in [-180, 180] (got {})", approach_angle_deg)));
  if (!(max_time_s > 0 && max_time_s <= 1e5))
    return std::unexpected(core::FieldError("max_time_s", fmt::format("must be in (0, 1e5] s (got {})", max_time_s)));
  if (!(start_distance_m > flyaround_distance_m && flyaround_distance_m > final_distance_m && final_distance_m > 0.08))
    return std::unexpected(
        core::FieldError("need", "start_distance_m > flyaround_distance_m > final_distance_m > 0.08"));
  if (!(std::abs(approach_angle_deg) <= 60.0))
    return std::unexpected(core::FieldError("approach_angle_deg", "must be within +-60"));
  if (!(rail_length_m > 0 && rail_length_m <= 10.0))
    return std::unexpected(core::FieldError("lab.rail_length_m", "must be in (0, 10]"));
  if (!mockup_position_m.allFinite())
    return std::unexpected(core::FieldError("lab.mockup_position_m", "must be finite"));
  if (!(max_speed_space_m_s > 0 && max_rotation_deg_s > 0))
    return std::unexpected(core::FieldError("speeds", "must be > 0"));
  if (!(max_time_s > 0)) return std::unexpected(core::FieldError("max_time_s", "must be > 0"));
  if (supersampling < 1 || supersampling > 8) return std::unexpected(core::FieldError("supersampling", "must be 1..8"));
  return {};
}

namespace {

// The lab: a rail along +z_f (y_f up), the arm on its carriage, the camera on its flange.
arm::SerialChain LabArm(const ClosedLoopConfig& c) {
  core::Mat3 eRc;
  eRc << 0, 1, 0, -1, 0, 0, 0, 0, 1;  // camera looking along the flange, image y = flange x
  return arm::Viper850OnRail(c.rail_length_m, SE3(eRc, Vec3(0, 0, 0.05)));
}

// Start: on the approach line, the target a little off the image centre; from seeds (the
// carriage 0.2 m along the rail, the base turned every 45 deg) the reachable
// configuration farthest from the joint limits.
std::expected<arm::JointVector, core::Error> StartJoints(const ClosedLoopConfig& c, const arm::SerialChain& chain,
                                                         const SE3& wMo) {
  const SE3 cMo0 = SE3(core::ExpSO3(Vec3(0, c.start_offset_deg * kDeg, 0)), Vec3::Zero()) *
                   servo::CameraOnApproachLine(c.start_distance_m, c.approach_angle_deg * kDeg);
  std::vector<arm::JointVector> seeds;
  for (int k = -3; k <= 3; ++k) {
    arm::JointVector seed(7);
    seed << 0.2, k * std::numbers::pi / 4, 0.0, 0.0, 0.0, std::numbers::pi / 2, 0.0;
    seeds.push_back(seed);
  }
  auto q0 = arm::InverseKinematics(chain, wMo * cMo0.Inverse(), seeds);
  if (!q0) return std::unexpected(core::Error::Unreachable("the start pose is out of the arm's reach: " + q0.error()));
  return *q0;
}

servo::ApproachPlanner Planner(const ClosedLoopConfig& c) {
  servo::ApproachGeometry geometry;
  geometry.flyaround_distance_m = c.flyaround_distance_m;
  geometry.final_distance_m = c.final_distance_m;
  geometry.approach_angle_rad = c.approach_angle_deg * kDeg;
  geometry.waypoint_tolerance_m = c.waypoint_tolerance_m;
  geometry.waypoint_tolerance_rad = c.waypoint_tolerance_deg * kDeg;
  geometry.dock_tolerance_m = c.dock_tolerance_m;
  geometry.dock_tolerance_rad = c.dock_tolerance_deg * kDeg;
  return servo::ApproachPlanner(geometry);
}

// The rendered lab: the target at wMo with the arm's links (seen by the third-person
// camera, shadowing the target), the floor, the target's support and the sun lamp; sun
// directions given in the target's frame.
struct Lab {
  models::RayScene scene;
  ArmInScene arm;
  sim::LightingSchedule lighting;
};

std::expected<Lab, core::Error> BuildLab(const ClosedLoopConfig& c, const Target& target, const arm::SerialChain& chain,
                                         const SE3& wMo) {
  auto scene = models::RayScene::Create();
  if (!scene) return std::unexpected(core::Error::Internal(scene.error()));
  if (auto ok = scene->AddObject(target.mesh, wMo); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  auto arm_in_scene = ArmInScene::Add(*scene, chain, SE3());
  if (!arm_in_scene) return std::unexpected(core::Error::Internal(arm_in_scene.error()));
  sim::LightingSchedule schedule = c.lighting;
  if (schedule.entries.empty()) schedule.entries.push_back({0.0, NominalSun()});
  for (auto& e : schedule.entries)
    for (auto& sun : e.lighting.suns) sun.direction_w = wMo.rotation() * sun.direction_w;
  auto fixtures = AddLabFixtures(*scene, target.mesh->Bounds(), wMo, schedule);
  if (!fixtures) return std::unexpected(core::Error::Internal(fixtures.error()));
  return Lab{std::move(*scene), std::move(*arm_in_scene), std::move(schedule)};
}

// The IBVS law's points: the mock-up's bus corners, or a file target's bounding-box corners.
std::vector<Vec3> IbvsCorners(const ClosedLoopConfig& c, const Target& target) {
  Vec3 lo, hi;
  if (c.target.builtin()) {
    hi = models::SatelliteParams{}.bus_size_m / 2, lo = -hi;
  } else {
    const auto box = target.mesh->Bounds();
    lo = box.min().cast<double>(), hi = box.max().cast<double>();
  }
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  return corners;
}

// The closed-loop kind on the one frame loop: each frame rendered from the arm's camera
// pose, then the servo law on the tracked pose, the arm's joints integrated, the phase
// switched on the tracked pose (what the chaser knows).
class ClosedLoopKind {
 public:
  // camera: the one that renders (the lab pinhole, with the scenario's lens distortion).
  // corners_o: the IBVS law's eight points (the box the target's features span).
  ClosedLoopKind(const ClosedLoopConfig& c, arm::SerialChain chain, Lab lab, arm::JointVector q0, const SE3& wMo,
                 core::Camera camera, std::vector<Vec3> corners_o)
      : c_(c),
        chain_(std::move(chain)),
        lab_(std::move(lab)),
        q_(std::move(q0)),
        wMo_(wMo),
        planner_(Planner(c)),
        camera_(std::move(camera)),
        renderer_(camera_, RenderOptions(c)),
        lab_renderer_(camera_, RenderOptions(c)),
        gain_(servo::Gain::Constant(c.lambda)),
        corners_(std::move(corners_o)) {
    run_.config = c;
    for (const arm::DhJoint& jl : chain_.joints) run_.joint_limits.emplace_back(jl.min_rad, jl.max_rad);
    last_camera_ = arm::ToolPose(chain_, q_).translation();
  }

  std::expected<void, core::Error> OpenVideos(const std::filesystem::path& dir);
  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, tracker::ModelTracker& tracker);
  std::expected<bool, core::Error> Act(int k, const tracker::ModelTracker& tracker, const tracker::TrackResult& r,
                                       const FrameRecord& record);
  // The run: per-frame records with the loop's own columns, phases, final error.
  std::expected<ClosedLoopRun, core::Error> Finish();

 private:
  static sim::RenderOptions RenderOptions(const ClosedLoopConfig& c) {
    sim::RenderOptions ro;
    ro.supersampling = c.supersampling;
    return ro;
  }
  sim::SensorModel Sensor(int k) const {
    return LabSensor(c_.seed, k, c_.read_noise_electrons, c_.shot_noise, c_.imperfect_camera);
  }
  core::Twist ServoTwist(const tracker::TrackResult& r, ClosedLoopFrame& f) const;
  void WriteVideoFrames(int k, const tracker::ModelTracker& tracker, const tracker::TrackResult& r,
                        const ClosedLoopFrame& f);

  static constexpr int kVideoEvery = 5;
  const ClosedLoopConfig& c_;
  arm::SerialChain chain_;
  Lab lab_;
  arm::JointVector q_;
  SE3 wMo_, wMc_, cMo_;
  servo::ApproachPlanner planner_;
  core::Camera camera_;
  sim::Renderer renderer_, lab_renderer_;
  servo::Gain gain_;
  std::vector<Vec3> corners_;
  sim::RenderOutput buffers_, lab_buffers_;
  std::optional<OverlayVideo> chaser_video_, lab_video_;
  std::chrono::steady_clock::time_point frame_start_;
  Vec3 last_camera_;
  int phase_frames_ = 0;
  ClosedLoopRun run_;
};

std::expected<void, core::Error> ClosedLoopKind::OpenVideos(const std::filesystem::path& dir) {
  auto a = OverlayVideo::Open(dir / "overlay.mp4", 15.0, cv::Size(camera_.width_px(), camera_.height_px()));
  if (!a) return std::unexpected(core::Error::Io(a.error()));
  chaser_video_.emplace(std::move(*a));
  auto b = OverlayVideo::Open(dir / "lab.mp4", 15.0, cv::Size(camera_.width_px(), camera_.height_px()));
  if (!b) return std::unexpected(core::Error::Io(b.error()));
  lab_video_.emplace(std::move(*b));
  return {};
}

std::expected<std::optional<AcquiredFrame>, core::Error> ClosedLoopKind::Acquire(int k,
                                                                                 tracker::ModelTracker& tracker) {
  const double t = k / c_.rate_hz;
  if (t > c_.max_time_s) return std::nullopt;
  frame_start_ = std::chrono::steady_clock::now();
  wMc_ = arm::ToolPose(chain_, q_);
  cMo_ = wMc_.Inverse() * wMo_;
  lab_.arm.Pose(lab_.scene, q_);
  lab_.scene.Commit();
  if (k == 0) tracker.Initialize(core::PerturbPose(cMo_, c_.initial_error, 0));  // the seed's manual initialisation
  renderer_.Render(lab_.scene, wMc_, lab_.lighting.entries[lab_.lighting.IndexAt(t)].lighting, Sensor(k), buffers_);
  return AcquiredFrame{buffers_.image, t, -1, planner_.phase().name, Truth::Pose(cMo_), std::nullopt};
}

core::Twist ClosedLoopKind::ServoTwist(const tracker::TrackResult& r, ClosedLoopFrame& f) const {
  const servo::ApproachPhase& ph = planner_.phase();
  const servo::ServoOutput s = c_.law == "2.5d"   ? servo::TwoHalfDServo(r.cMo, ph.cdMo, Vec3::Zero(), gain_)
                               : c_.law == "pbvs" ? servo::PositionBasedServo(r.cMo, ph.cdMo, gain_)
                                                  : servo::ImageBasedServo(r.cMo, ph.cdMo, corners_, gain_);
  f.servo_error = s.error.norm();
  core::Twist v = r.target_found ? s.v : core::Twist::Zero();  // a lost frame: stop and wait
  const double v_max = c_.max_speed_lab_m_s(), w_max = c_.max_rotation_deg_s * kDeg;
  v *= std::min({1.0, v_max / std::max(1e-12, v.head<3>().norm()), w_max / std::max(1e-12, v.tail<3>().norm())});
  return v;
}

std::expected<bool, core::Error> ClosedLoopKind::Act(int k, const tracker::ModelTracker& tracker,
                                                     const tracker::TrackResult& r, const FrameRecord& record) {
  ClosedLoopFrame f;
  f.record = record;
  f.v = ServoTwist(r, f);
  const arm::JointCommand cmd = arm::ToolTwistToJointVelocities(chain_, q_, f.v);
  std::vector<int> clamped;
  q_ = arm::IntegrateJoints(chain_, q_, cmd.qdot, 1.0 / c_.rate_hz, &clamped);
  run_.joint_limit_violations += static_cast<int>(clamped.size());
  run_.min_joint_margin = std::min(run_.min_joint_margin, arm::JointLimitMargin(chain_, q_));
  f.loop_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start_).count();
  const core::PoseError to_goal = core::PoseDifference(cMo_, planner_.phase().cdMo);
  f.err_t_m = to_goal.translation_m;
  f.err_r_deg = to_goal.rotation_rad / kDeg;
  f.q = q_;
  const auto centre = camera_.ProjectPoint(cMo_.translation());
  f.in_view = centre && camera_.InImage(*centre);
  run_.target_always_in_view = run_.target_always_in_view && f.in_view;
  if (centre) {
    f.image_x_px = centre->x(), f.image_y_px = centre->y();
    const core::Vec2 image_centre(0.5 * (camera_.width_px() - 1), 0.5 * (camera_.height_px() - 1));
    run_.max_image_excursion_px = std::max(run_.max_image_excursion_px, (*centre - image_centre).norm());
  }
  run_.path_length_m += (wMc_.translation() - last_camera_).norm();
  last_camera_ = wMc_.translation();
  if (chaser_video_ && k % kVideoEvery == 0) WriteVideoFrames(k, tracker, r, f);
  run_.frames.push_back(f);
  ++phase_frames_;
  // Phase switching on the tracked pose, only where the tracker vouches for it: an UNCERTAIN
  // frame keeps the servo going but never ends a phase (nor declares the docking).
  if (!planner_.Update(r.cMo, r.target_found && !r.uncertain)) return true;
  run_.phases.push_back({record.phase, phase_frames_, to_goal.translation_m, to_goal.rotation_rad / kDeg});
  phase_frames_ = 0;
  run_.converged = planner_.done();
  return !run_.converged;
}

void ClosedLoopKind::WriteVideoFrames(int k, const tracker::ModelTracker& tracker, const tracker::TrackResult& r,
                                      const ClosedLoopFrame& f) {
  chaser_video_->Write(
      DrawTrackedFrame(buffers_.image, tracker, r.level, r.cMo,
                       fmt::format("t {:.0f} s  {}  {}  {}  goal {:.1f} mm {:.2f} deg", f.record.t_s, f.record.phase,
                                   f.record.model, ToString(f.record.state), 1e3 * f.err_t_m, f.err_r_deg)));
  sim::SensorModel sensor = Sensor(k);
  sensor.frame_index += 1000000;  // its own noise
  sim::Lighting lab_light = lab_.lighting.entries[lab_.lighting.IndexAt(f.record.t_s)].lighting;
  lab_light.ambient = std::max(lab_light.ambient, 0.25);  // the lab's room light, for the viewer only
  const SE3 wMlab = core::LookAt(Vec3(3.4, 2.0, -2.8), Vec3(-0.3, 0.8, 0.3), Vec3(0, 1, 0));
  lab_renderer_.Render(lab_.scene, wMlab, lab_light, sensor, lab_buffers_);
  cv::Mat lab = ToBgr8(lab_buffers_.image);
  DrawCaption(lab, fmt::format("lab view  t {:.0f} s  {}", f.record.t_s, f.record.phase));
  lab_video_->Write(lab);
}

std::expected<ClosedLoopRun, core::Error> ClosedLoopKind::Finish() {
  if (auto ok = OverlayVideo::CloseIfOpen(chaser_video_); !ok) return std::unexpected(ok.error());
  if (auto ok = OverlayVideo::CloseIfOpen(lab_video_); !ok) return std::unexpected(ok.error());
  if (run_.frames.empty()) return std::unexpected(core::Error::Internal("the closed loop ran no frame"));
  const ClosedLoopFrame& last = run_.frames.back();
  if (!run_.converged) run_.phases.push_back({planner_.phase().name, phase_frames_, last.err_t_m, last.err_r_deg});
  const core::PoseError final_error = core::PoseDifference(last.record.truth->pose, planner_.phases().back().cdMo);
  run_.final_t_m = final_error.translation_m;
  run_.final_r_deg = final_error.rotation_rad / kDeg;
  return std::move(run_);
}

}  // namespace

std::expected<ClosedLoopRun, core::Error> RunClosedLoop(const ClosedLoopConfig& c,
                                                        const std::filesystem::path& video_dir) {
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  // The mock-up beyond the rail's far end, its docking axis pointing back along the rail.
  const SE3 wMo(core::ExpSO3(Vec3(0, std::numbers::pi, 0)), c.mockup_position_m);
  arm::SerialChain chain = LabArm(c);
  auto render_camera = RenderCamera(models::SpaceScaling{}.LabCamera(), c.imperfect_camera);
  if (!render_camera) return std::unexpected(core::Error::BadInput(render_camera.error()));
  auto tracker_camera = TrackerCamera(*render_camera, c.imperfect_camera);
  if (!tracker_camera) return std::unexpected(core::Error::BadInput(tracker_camera.error()));
  auto target = LoadTarget(c.target, &*tracker_camera);
  if (!target) return std::unexpected(target.error());
  if (!(c.final_distance_m > target->approach_face_z_m))
    return std::unexpected(core::Error::BadInput(
        fmt::format("final_distance_m {} m is inside the target (its approach face is at {:.4f} m)", c.final_distance_m,
                    target->approach_face_z_m)));
  auto lab = BuildLab(c, *target, chain, wMo);
  if (!lab) return std::unexpected(lab.error());
  auto target_scene = models::RayScene::Create();  // the tracker's, object frame
  if (!target_scene) return std::unexpected(core::Error::Internal(target_scene.error()));
  if (auto ok = target_scene->AddObject(target->mesh, SE3()); !ok)
    return std::unexpected(core::Error::BadInput(ok.error()));
  target_scene->Commit();
  tracker::ModelTrackerConfig tc;
  tc.levels = target->Levels("C2");
  c.health.ApplyTo(tc);
  auto tracker = tracker::ModelTracker::Create(tc, *tracker_camera, &*target_scene);
  if (!tracker) return std::unexpected(core::Error::BadInput(tracker.error()));
  auto q0 = StartJoints(c, chain, wMo);
  if (!q0) return std::unexpected(q0.error());
  ClosedLoopKind kind(c, std::move(chain), std::move(*lab), std::move(*q0), wMo, *render_camera,
                      IbvsCorners(c, *target));
  if (!video_dir.empty()) {
    if (auto ok = kind.OpenVideos(video_dir); !ok) return std::unexpected(ok.error());
  }
  // Each FrameRecord is kept in its ClosedLoopFrame by Act.
  if (auto records = RunTrackingLoop(kind, *tracker); !records) return std::unexpected(records.error());
  return kind.Finish();
}

std::string ClosedLoopSummaryJson(const ClosedLoopRun& run) {
  std::vector<FrameRecord> records;
  double loop_ms = 0.0;
  for (const auto& f : run.frames) records.push_back(f.record), loop_ms += f.loop_ms;
  nlohmann::json j = TrackingSummaryJson(records);  // frames, tracked_frames, model_switches, ms_per_frame, error
  j["kind"] = "closed_loop";
  j["name"] = run.config.name;
  j["law"] = run.config.law;
  j["converged"] = run.converged;
  for (const auto& p : run.phases)
    j["phases"].push_back(
        {{"name", p.name}, {"frames", p.frames}, {"end_error_m", p.end_error_m}, {"end_error_deg", p.end_error_deg}});
  j["final_error"] = {{"t_m", run.final_t_m}, {"r_deg", run.final_r_deg}};
  j["joint_limit_violations"] = run.joint_limit_violations;
  j["joint_limits"] = run.joint_limits;
  j["min_joint_margin"] = run.min_joint_margin;
  j["target_always_in_view"] = run.target_always_in_view;
  j["path_length_m"] = run.path_length_m;
  j["max_image_excursion_px"] = run.max_image_excursion_px;
  j["loop_ms_per_frame"] = run.frames.empty() ? 0.0 : loop_ms / run.frames.size();  // render, track, servo, arm
  j["max_speed_lab_m_s"] = run.config.max_speed_lab_m_s();
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteClosedLoopOutputs(const ClosedLoopRun& run,
                                                        const std::filesystem::path& out_dir) {
  // The one recorder's columns, then the closed loop's own.
  std::string csv = FrameCsvHeader() +
                    ",servo_error,goal_err_t_m,goal_err_r_deg,vx,vy,vz,wx,wy,wz,q1,q2,q3,q4,q5,q6,q7,in_view,"
                    "image_x_px,image_y_px,loop_ms\n";
  for (const auto& f : run.frames) {
    csv += FrameCsvColumns(f.record);
    csv += fmt::format(",{:.6e},{:.6e},{:.5f}", f.servo_error, f.err_t_m, f.err_r_deg);
    for (int i = 0; i < 6; ++i) csv += fmt::format(",{:.6e}", f.v[i]);
    for (int i = 0; i < 7; ++i) csv += fmt::format(",{:.6f}", i < f.q.size() ? f.q[i] : 0.0);
    csv += fmt::format(",{},{:.2f},{:.2f},{:.3f}\n", f.in_view ? 1 : 0, f.image_x_px, f.image_y_px, f.loop_ms);
  }
  if (auto ok = core::WriteFileAtomically(out_dir / "frames.csv", csv); !ok) return ok;
  return core::WriteFileAtomically(out_dir / "summary.json", ClosedLoopSummaryJson(run));
}

}  // namespace homing::scenarios
