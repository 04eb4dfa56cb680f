#pragma once
// A rover run's data set: the stereo pairs of one traverse
// (straight at the rock, crab around it, or turn in place beside it, seed 001 5.1-5.3),
// what the tracker gets at each stop (images, models placed by the pose estimate) and,
// for scoring only, the truth; and the targets picked in the first image.
#include <expected>
#include <optional>
#include <vector>

#include "homing/core/error.hpp"
#include "homing/scenarios/hazcam_rig.hpp"
#include "homing/scenarios/navcam_rig.hpp"
#include "homing/scenarios/rover.hpp"
#include "homing/sim/rover_world.hpp"

namespace homing::scenarios {

// A commanded rover motion in its own frame (x forward, y left), the translation before
// the turn.
struct RoverCommand {
  double forward_m = 0.0, left_m = 0.0, turn_rad = 0.0;
};

struct PlanarPose {
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
};

// The rover's true planar pose (settled on the terrain) and the pose estimate: wheel
// odometry for position and heading, pitch and roll from the IMU (simulated from the
// truth: gravity is observable at a stop).
struct RoverPoses {
  PlanarPose truth;
  double heading_est = 0.0;
  core::SE3 sMr_est;
  static RoverPoses Start(const sim::RoverWorld& world, const PlanarPose& start);  // the estimate exact
  core::SE3 TrueSMr(const sim::RoverWorld& world) const {
    return world.SettledPose(truth.x_m, truth.y_m, truth.heading_rad);
  }
};

// Executes the command: the truth with the slip fraction (clamped to [0, 1]) along the
// motion and a heading error, the estimate as commanded. Returns the fraction moved.
// imu false: the estimate's body is taken level (wheels alone).
double ExecuteCommand(const sim::RoverWorld& world, const RoverCommand& command, double slip, double turn_error_rad,
                      RoverPoses& poses, bool imu = true);

// The rock surface point a pixel sees through cam, if rock (not the terrain or another
// rock) is there (the simulator's ray cast: target picking and scoring only).
std::optional<core::Vec3> OnRock(const sim::RoverWorld& world, const core::CahvorCamera& cam, int rock,
                                 const core::Vec2& px);

// Visual odometry along a traverse: its steps, those that passed the failure test, why
// the others fell back ("stop k: reason"), and its time.
struct VoLog {
  int steps = 0, converged = 0;
  std::vector<std::string> failures;
  double ms_total = 0.0;
};

// The VO state between stops: the last pair's keyframe and the estimate it was taken at.
struct VoTrack {
  std::optional<tracker::vo::VoKeyframe> keyframe;
  core::SE3 sMr_keyframe;
};

// Visual odometry's part of the pose estimate at a stop (seed 000 "Estimate Pose"): the
// pair just taken against the last one, seeded by the wheels' prediction in
// poses.sMr_est; on success the estimate becomes VO's, else it stays the prediction
// (logged). The frame's cameras are placed in the rover frame (the navcams' at this
// stop's mast angles, known from the encoders, or the body-fixed hazcams').
std::expected<void, core::Error> StepVisualOdometry(const RoverConfig& c, const tracker::vo::StereoFrame& frame,
                                                    int stop, VoTrack& vo, RoverPoses& poses, VoLog& log);
// The navcam pair as VO's frame, in the rover frame at these mast angles.
std::expected<tracker::vo::StereoFrame, core::Error> NavcamVoFrame(const NavcamRig& rig, const arm::MastAngles& angles,
                                                                   const cv::Mat& left, const cv::Mat& right);
// The hazcams a VO run on them keeps (empty unless pose_estimator is vo on hazcams).
std::optional<HazcamView> MakeHazcams(const RoverConfig& c);
// The pair VO runs on at stop k: the navcams' just taken, or a hazcam pair rendered now
// from the truth (its time added to render_ms).
std::expected<tracker::vo::StereoFrame, core::Error> VoFrame(const RoverConfig& c, const NavcamRig& rig,
                                                             std::optional<HazcamView>& hazcams,
                                                             const arm::MastAngles& angles, const cv::Mat& left,
                                                             const cv::Mat& right, const sim::RoverWorld& world,
                                                             const core::SE3& sMr_true, int k, double& render_ms);

struct DataStop {
  tracker::target::StereoStop stop;
  core::CahvorCamera left_true;       // scoring only
  double commanded_since_last_m = 0;  // the odometry's distance since the previous stop
  double distance_m = 0.0;            // true rover-rock distance (scoring and target picking)
};

struct DataSet {
  std::vector<DataStop> stops;
  double render_ms_per_pair = 0.0;
  std::vector<double> slip_pct;           // per translating step: 1 - true / commanded distance
  double travelled_m = 0.0;               // true
  double odometry_error_m = 0.0;          // the pose estimate's final position error
  double wheel_error_m = 0.0;             // the wheels-and-IMU twin's (the same draws, never corrected)
  VoLog vo;                               // visual odometry's steps (pose_estimator: vo)
  std::vector<NavcamExposure> exposures;  // per stop
  // The traverse as the one loop recorded it: per stop the pose estimate (the rock's frame
  // in the rover's, rMo), against the truth (scoring only), LOST where VO failed.
  std::vector<FrameRecord> traverse;
};

// The traverse of c.motion on the one frame loop, a stereo pair at each stop with the mast aimed through the
// pose estimate at the rock's centre, which the collection script is given as a 3-D
// site-frame designation (the data set is collected once for every configuration; no
// tracker steers it). The pose estimate: odometry (commanded motion), with pitch and
// roll from the IMU simulated from the truth (gravity is observable at a stop); the
// truth: the command with slip along the motion and a heading error per step.
std::expected<DataSet, core::Error> CollectDataSet(const RoverConfig& c, const sim::RoverWorld& world,
                                                   const NavcamRig& rig);

// A target the scientist picks in the first left image. Picking uses the simulator's ray
// casts (scenario input, like the seed's hand-picked targets): each target's 3-D point is
// the truth it is scored against.
struct PickedTarget {
  core::Vec2 designated_px = core::Vec2::Zero();
  core::Vec3 p_s = core::Vec3::Zero();  // the surface point seen at designated_px (scoring)
  // A site-point designation's given point: p_s plus the map's error, drawn once per
  // target; the tracker projects it, so designated_px and p_s follow from it.
  core::Vec3 designated_s = core::Vec3::Zero();
  bool boundary = false;  // deliberately on the rock's occluding boundary (seed 001 5.2)
};

// Seed 001 Fig. 7: c.targets points on the rock's face in two lines of equal spacing, each
// with its whole template on the rock, in the first image and in the last (the operating
// guideline applied to the whole traverse: a ledge that turns into a silhouette as the
// view steepens is no place for a target); then c.boundary_targets points whose template straddles the rock's
// top silhouette (the badly selected target of seed 001 Fig. 9).
std::vector<PickedTarget> PickTargets(const RoverConfig& c, const sim::RoverWorld& world, const DataSet& data,
                                      int template_px);

// The step a skip gives (seed 001 5.1: skipping N images makes a straight step
// 1 - (1 - f)^(N + 1) of the distance; a crab or turn step is N + 1 base steps).
struct StepSize {
  double pct = 0.0;  // of the target distance (straight: along track; crab: the chord)
  double deg = 0.0;  // heading change (crab, turn in place)
};
StepSize StepOf(const RoverConfig& c, int skip);

}  // namespace homing::scenarios
