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
#include "homing/scenarios/overlay.hpp"
#include "homing/servo/approach_planner.hpp"
#include "homing/servo/servo_law.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/edge_tracker.hpp"
#include "run_summary.hpp"

namespace homing::scenarios {
namespace {

using core::kDeg;
using core::SE3;
using core::Vec3;

}  // namespace

std::expected<void, std::string> ClosedLoopConfig::Validate() const {
  if (law != "2.5d" && law != "pbvs" && law != "ibvs")
    return std::unexpected(fmt::format("law must be 2.5d, pbvs or ibvs (got '{}')", law));
  if (!(lambda > 0)) return std::unexpected(std::string("lambda must be positive"));
  if (!(rate_hz > 0)) return std::unexpected(std::string("rate_hz must be positive"));
  if (!(start_distance_m > flyaround_distance_m && flyaround_distance_m > final_distance_m && final_distance_m > 0.08))
    return std::unexpected(std::string("need start_distance_m > flyaround_distance_m > final_distance_m > 0.08"));
  if (!(std::abs(approach_angle_deg) <= 60.0))
    return std::unexpected(std::string("approach_angle_deg must be within +-60"));
  if (!(rail_length_m > 0 && rail_length_m <= 10.0))
    return std::unexpected(std::string("lab.rail_length_m must be in (0, 10]"));
  if (!mockup_position_m.allFinite()) return std::unexpected(std::string("lab.mockup_position_m must be finite"));
  if (!(max_speed_space_m_s > 0 && max_rotation_deg_s > 0)) return std::unexpected(std::string("speeds must be > 0"));
  if (!(max_time_s > 0)) return std::unexpected(std::string("max_time_s must be > 0"));
  if (supersampling < 1 || supersampling > 8) return std::unexpected(std::string("supersampling must be 1..8"));
  return {};
}

std::expected<ClosedLoopRun, core::Error> RunClosedLoop(const ClosedLoopConfig& c,
                                                        const std::filesystem::path& video_dir) {
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  // The lab: a rail along +z_f (y_f up), the arm on its carriage, the mock-up beyond the
  // rail's far end with its docking axis pointing back along the rail.
  core::Mat3 eRc;
  eRc << 0, 1, 0, -1, 0, 0, 0, 0, 1;  // camera looking along the flange, image y = flange x
  const SE3 eMc(eRc, Vec3(0, 0, 0.05));
  const arm::SerialChain chain = arm::Viper850OnRail(c.rail_length_m, eMc);
  const SE3 wMo(core::ExpSO3(Vec3(0, std::numbers::pi, 0)), c.mockup_position_m);
  models::SatelliteParams params;
  auto render_scene = models::BuildSatelliteScene(params, wMo);
  if (!render_scene) return std::unexpected(core::Error::Internal(render_scene.error()));
  // The arm in the lab scene: seen by the third-person camera, shadowing the mock-up.
  auto arm_in_scene = ArmInScene::Add(*render_scene, chain, SE3());
  if (!arm_in_scene) return std::unexpected(core::Error::Internal(arm_in_scene.error()));
  auto target_scene = models::BuildSatelliteScene(params);  // the tracker's, object frame
  if (!target_scene) return std::unexpected(core::Error::Internal(target_scene.error()));
  const core::PinholeCamera camera = models::SpaceScaling{}.LabCamera();
  sim::RenderOptions ro;
  ro.supersampling = c.supersampling;
  const sim::Renderer renderer(camera, ro);
  sim::LightingSchedule schedule = c.lighting;
  if (schedule.entries.empty()) schedule.entries.push_back({0.0, NominalSun()});
  // Sun directions are given in the mock-up's frame, as in the open-loop scenarios.
  for (auto& e : schedule.entries)
    for (auto& sun : e.lighting.suns) sun.direction_w = wMo.rotation() * sun.direction_w;

  tracker::edge::EdgeTrackerConfig tc;
  tc.levels = tracker::edge::PresetC2(models::BuildSatelliteFarModel(params), models::BuildSatelliteNearModel(params));
  auto tracker = tracker::edge::EdgeTracker::Create(tc, camera, &*target_scene);
  if (!tracker) return std::unexpected(core::Error::BadInput(tracker.error()));

  // Start: on the approach line, the target a little off the image centre.
  const double theta = c.approach_angle_deg * kDeg;
  const SE3 cMo0 = SE3(core::ExpSO3(Vec3(0, c.start_offset_deg * kDeg, 0)), Vec3::Zero()) *
                   servo::CameraOnApproachLine(c.start_distance_m, theta);
  // Seeds: the carriage 0.2 m along the rail, the arm's base turned every 45 deg; the
  // start is the reachable configuration farthest from the joint limits.
  std::vector<arm::JointVector> seeds;
  for (int k = -3; k <= 3; ++k) {
    arm::JointVector seed(7);
    seed << 0.2, k * std::numbers::pi / 4, 0.0, 0.0, 0.0, std::numbers::pi / 2, 0.0;
    seeds.push_back(seed);
  }
  auto q0 = arm::InverseKinematics(chain, wMo * cMo0.Inverse(), seeds);
  if (!q0) return std::unexpected(core::Error::Unreachable("the start pose is out of the arm's reach: " + q0.error()));
  arm::JointVector q = *q0;

  servo::ApproachGeometry geometry;
  geometry.flyaround_distance_m = c.flyaround_distance_m;
  geometry.final_distance_m = c.final_distance_m;
  geometry.approach_angle_rad = theta;
  geometry.waypoint_tolerance_m = c.waypoint_tolerance_m;
  geometry.waypoint_tolerance_rad = c.waypoint_tolerance_deg * kDeg;
  geometry.dock_tolerance_m = c.dock_tolerance_m;
  geometry.dock_tolerance_rad = c.dock_tolerance_deg * kDeg;
  servo::ApproachPlanner planner(geometry);
  // IBVS: the bus box's corners.
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) {
    const Vec3 h = params.bus_size_m / 2;
    corners.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
  }
  const servo::Gain gain = servo::Gain::Constant(c.lambda);
  const double dt = 1.0 / c.rate_hz, v_max = c.max_speed_lab_m_s(), w_max = c.max_rotation_deg_s * kDeg;

  // Videos: the chaser's view with the tracked model, and a third-person lab camera.
  constexpr int kVideoEvery = 5;
  std::optional<OverlayVideo> chaser_video, lab_video;
  const SE3 wMlab = core::LookAt(Vec3(2.6, 1.7, -0.4), Vec3(0.1, 0.55, 1.0), Vec3(0, 1, 0));
  const sim::Renderer lab_renderer(camera, ro);
  sim::RenderOutput lab_buffers;
  if (!video_dir.empty()) {
    auto a = OverlayVideo::Open(video_dir / "overlay.mp4", 15.0, cv::Size(640, 480));
    if (!a) return std::unexpected(core::Error::Io(a.error()));
    chaser_video.emplace(std::move(*a));
    auto b = OverlayVideo::Open(video_dir / "lab.mp4", 15.0, cv::Size(640, 480));
    if (!b) return std::unexpected(core::Error::Io(b.error()));
    lab_video.emplace(std::move(*b));
  }
  ClosedLoopRun run;
  run.config = c;
  for (const arm::DhJoint& jl : chain.joints) run.joint_limits.emplace_back(jl.min_rad, jl.max_rad);
  int phase_frames = 0;
  sim::RenderOutput buffers;
  Vec3 last_camera = (wMo * cMo0.Inverse()).translation();
  for (int k = 0; k * dt <= c.max_time_s; ++k) {
    const SE3 wMc = arm::ToolPose(chain, q);
    const SE3 cMo = wMc.Inverse() * wMo;
    arm_in_scene->Pose(*render_scene, q);
    render_scene->Commit();
    if (k == 0) tracker->Initialize(cMo);  // the seed's manual initialisation
    sim::SensorModel sensor;
    sensor.seed = c.seed;
    sensor.frame_index = static_cast<std::uint64_t>(k);
    sensor.read_noise_electrons = c.read_noise_electrons;
    sensor.shot_noise = c.shot_noise;
    const auto t0 = std::chrono::steady_clock::now();
    renderer.Render(*render_scene, wMc, schedule.entries[schedule.IndexAt(k * dt)].lighting, sensor, buffers);
    const auto r = tracker->Track(buffers.image);
    const servo::ApproachPhase& ph = planner.phase();
    servo::ServoOutput s = c.law == "2.5d"   ? servo::TwoHalfDServo(r.cMo, ph.cdMo, Vec3::Zero(), gain)
                           : c.law == "pbvs" ? servo::PositionBasedServo(r.cMo, ph.cdMo, gain)
                                             : servo::ImageBasedServo(r.cMo, ph.cdMo, corners, gain);
    core::Twist v = r.target_found ? s.v : core::Twist::Zero();  // a lost frame: stop and wait
    const double scale =
        std::min({1.0, v_max / std::max(1e-12, v.head<3>().norm()), w_max / std::max(1e-12, v.tail<3>().norm())});
    v *= scale;
    const arm::JointCommand cmd = arm::ToolTwistToJointVelocities(chain, q, v);
    std::vector<int> clamped;
    q = arm::IntegrateJoints(chain, q, cmd.qdot, dt, &clamped);
    run.joint_limit_violations += static_cast<int>(clamped.size());
    run.min_joint_margin = std::min(run.min_joint_margin, arm::JointLimitMargin(chain, q));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    ClosedLoopFrame f;
    f.t_s = k * dt;
    f.phase = ph.name;
    f.model = r.model;
    f.state = std::string(core::ToString(r.status.state));
    f.tracked = r.target_found;
    f.cMo_true = cMo;
    f.cMo_est = r.cMo;
    f.servo_error = s.error.norm();
    const core::PoseError to_goal = core::PoseDifference(cMo, ph.cdMo);
    f.err_t_m = to_goal.translation_m;
    f.err_r_deg = to_goal.rotation_rad / kDeg;
    f.v = v;
    f.q = q;
    const auto centre = camera.ProjectPoint(cMo.translation());
    f.in_view = centre && camera.InImage(*centre);
    if (centre) f.image_x_px = centre->x(), f.image_y_px = centre->y();
    run.target_always_in_view = run.target_always_in_view && f.in_view;
    if (centre) {
      run.max_image_excursion_px =
          std::max(run.max_image_excursion_px, (*centre - core::Vec2(camera.cx, camera.cy)).norm());
    }
    const Vec3 cam = wMc.translation();
    run.path_length_m += (cam - last_camera).norm();
    last_camera = cam;
    f.ms = ms;
    if (chaser_video && k % kVideoEvery == 0) {
      cv::Mat canvas = ToBgr8(buffers.image);
      DrawEdgeModel(canvas, tracker->modality(r.level), r.cMo, cv::Scalar(255, 200, 0));
      DrawSites(canvas, tracker->modality(r.level).sites());
      DrawCaption(canvas, fmt::format("t {:.0f} s  {}  {}  {}  goal {:.1f} mm {:.2f} deg", f.t_s, f.phase, f.model,
                                      f.state, 1e3 * f.err_t_m, f.err_r_deg));
      chaser_video->Write(canvas);
      sensor.frame_index += 1000000;  // its own noise
      sim::Lighting lab_light = schedule.entries[schedule.IndexAt(k * dt)].lighting;
      lab_light.ambient = std::max(lab_light.ambient, 0.25);  // the lab's room light, for the viewer only
      lab_renderer.Render(*render_scene, wMlab, lab_light, sensor, lab_buffers);
      cv::Mat lab = ToBgr8(lab_buffers.image);
      DrawCaption(lab, fmt::format("lab view  t {:.0f} s  {}", f.t_s, f.phase));
      lab_video->Write(lab);
    }
    run.frames.push_back(f);
    ++phase_frames;

    // Phase switching on the tracked pose (what the chaser knows).
    if (planner.Update(r.cMo, r.target_found)) {
      run.phases.push_back({ph.name, phase_frames, to_goal.translation_m, to_goal.rotation_rad / kDeg});
      phase_frames = 0;
      if (planner.done()) {
        run.converged = true;
        break;
      }
    }
  }
  if (chaser_video) {
    if (auto ok = chaser_video->Close(); !ok) return std::unexpected(core::Error::Io(ok.error()));
    if (auto ok = lab_video->Close(); !ok) return std::unexpected(core::Error::Io(ok.error()));
  }
  if (!run.converged) {
    const auto& last = run.frames.back();
    run.phases.push_back({planner.phase().name, phase_frames, last.err_t_m, last.err_r_deg});
  }
  const auto& last = run.frames.back();
  const core::PoseError final_error = core::PoseDifference(last.cMo_true, planner.phases().back().cdMo);
  run.final_t_m = final_error.translation_m;
  run.final_r_deg = final_error.rotation_rad / kDeg;
  return run;
}

std::string ClosedLoopSummaryJson(const ClosedLoopRun& run) {
  nlohmann::json j;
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
  j["frames"] = run.frames.size();
  int tracked = 0;
  double ms = 0.0;
  for (const auto& f : run.frames) tracked += f.tracked, ms += f.ms;
  j["tracked_frames"] = tracked;
  j["path_length_m"] = run.path_length_m;
  j["max_image_excursion_px"] = run.max_image_excursion_px;
  j["ms_per_frame"] = run.frames.empty() ? 0.0 : ms / run.frames.size();
  j["max_speed_lab_m_s"] = run.config.max_speed_lab_m_s();
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteClosedLoopOutputs(const ClosedLoopRun& run,
                                                        const std::filesystem::path& out_dir) {
  std::string csv =
      "t_s,phase,model,tracked,state,gt_tx,gt_ty,gt_tz,gt_tux,gt_tuy,gt_tuz,est_tx,est_ty,est_tz,est_tux,est_tuy,"
      "est_tuz,servo_error,goal_err_t_m,goal_err_r_deg,vx,vy,vz,wx,wy,wz,q1,q2,q3,q4,q5,q6,q7,image_x_px,image_y_px,"
      "ms\n";
  for (const auto& f : run.frames) {
    const Vec3 g = f.cMo_true.translation(), gu = f.cMo_true.ThetaU();
    const Vec3 e = f.cMo_est.translation(), eu = f.cMo_est.ThetaU();
    csv += fmt::format("{:.4f},{},{},{},{},", f.t_s, f.phase, f.model, f.tracked ? 1 : 0, f.state);
    csv += fmt::format("{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},", g.x(), g.y(), g.z(), gu.x(), gu.y(), gu.z());
    csv += fmt::format("{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},", e.x(), e.y(), e.z(), eu.x(), eu.y(), eu.z());
    csv += fmt::format("{:.6e},{:.6e},{:.5f},", f.servo_error, f.err_t_m, f.err_r_deg);
    for (int i = 0; i < 6; ++i) csv += fmt::format("{:.6e},", f.v[i]);
    for (int i = 0; i < 7; ++i) csv += fmt::format("{:.6f},", i < f.q.size() ? f.q[i] : 0.0);
    csv += fmt::format("{:.2f},{:.2f},{:.3f}\n", f.image_x_px, f.image_y_px, f.ms);
  }
  if (auto ok = core::WriteFileAtomically(out_dir / "frames.csv", csv); !ok) return ok;
  return core::WriteFileAtomically(out_dir / "summary.json", ClosedLoopSummaryJson(run));
}

}  // namespace homing::scenarios
