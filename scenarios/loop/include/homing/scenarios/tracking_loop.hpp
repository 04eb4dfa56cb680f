#pragma once
// The one frame loop of every tracking run (open loop, sequence, closed loop, the rover's
// stop-and-track approach), and its one per-frame record. A run kind supplies only what
// is new (the stop-and-track design of both halves, seed 000 section 5 / seed 004 IV):
// Acquire a frame (render it, read it; its time, phase and ground truth where there is
// one), the loop tracks it (tracker.Track(image), or the kind's Track(tracker, frame)
// when its tracker needs more than one image) and records it, then Act on the estimate
// (log, servo the arm, drive the rover by core::DecideAtStop, write a video frame) and
// say whether to go on.
#include <chrono>
#include <concepts>
#include <expected>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "homing/core/error.hpp"
#include "homing/core/se3.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/tracker/model_tracker.hpp"
#include "homing/tracker/target/point_stereo_tracker.hpp"
#include "homing/tracker/target/visual_target_tracker.hpp"
#include "homing/tracker/vo/visual_odometry.hpp"

namespace homing::scenarios {

// The state of a frame's estimate: the tracker's NORMAL / LOST / FAILED, and UNCERTAIN for
// a tracked frame whose own covariance does not vouch for the health policy's bound.
enum class FrameState { kNormal, kUncertain, kLost, kFailed };
std::string_view ToString(FrameState state);  // "NORMAL", "UNCERTAIN", "LOST", "FAILED"
FrameState FrameStateOf(core::TrackerState state, bool uncertain = false);

// What a frame's tracker estimated, in its tracking frame: a pose (the model tracker's cMo,
// a VO motion r1Mr0) or a point (a rover target p_c or p_r, the NN tracker's range D* on
// the optical axis), with its covariance (a pose's: the left perturbation (v, w); a
// point's: the top-left 3x3 block, the rest zero).
struct Estimate {
  enum class Type { kPose, kPoint };
  Type type = Type::kPose;
  core::SE3 pose;                         // kPose
  core::Vec3 point = core::Vec3::Zero();  // kPoint
  core::Mat6 covariance = core::Mat6::Zero();

  static Estimate Pose(const core::SE3& pose, const core::Mat6& covariance);
  static Estimate Point(const core::Vec3& point, const core::Mat3& covariance);
  bool oriented() const { return type == Type::kPose; }
  core::Vec3 position() const { return oriented() ? pose.translation() : point; }
};

// The truth of a frame, for scoring only: the target's pose, or the point's position, in
// the same frame as the estimate.
struct Truth {
  core::SE3 pose;
  bool oriented = true;  // false: a point target (only pose.translation() is its position)
  static Truth Pose(const core::SE3& pose) { return {pose, true}; }
  static Truth Point(const core::Vec3& p) { return {core::SE3(core::Mat3::Identity(), p), false}; }
  core::Vec3 position() const { return pose.translation(); }
};

// One frame of any run: the same fields, frames.csv columns and summary keys for all.
struct FrameRecord {
  int index = 0;
  double t_s = 0.0;
  std::string phase;        // the run's phase ("" where a kind has none)
  double distance_m = 0.0;  // camera-target distance: the truth's where known, else the estimate's
  std::string model;
  FrameState state = FrameState::kNormal;
  int level = 0;
  bool tracked = false;
  int sites = 0, found = 0, klt_points = 0;
  Estimate estimate;
  std::optional<Truth> truth;
  double err_pct[3] = {0, 0, 0};  // position error in the estimate's frame, % of the distance
  double err_deg[3] = {0, 0, 0};  // rotation error (theta-u of est * true^-1) per axis; zero for a point
  double track_ms = 0.0;          // Track() alone
  // The health's measures (the model tracker's frames; -1 where not measured) and why the
  // frame is not NORMAL (tracker::FrameReason's name, "" where it is).
  double found_fraction = -1.0;  // edge sites found of those with contrast
  int dropped = 0;               // edge sites without contrast
  double residual_px = -1.0;
  double start_chamfer_px = -1.0, start_explained = -1.0;  // the start check, where it ran
  double sigma_position_pct = -1.0, sigma_rotation_deg = -1.0;
  bool reacquiring = false;  // searched from the last tracked pose after FAILED
  bool reacquired = false;   // ... and found the target
  std::string reason;
};

// What a run kind hands the loop for frame k.
struct AcquiredFrame {
  cv::Mat image;  // grey
  double t_s = 0.0;
  int source_index = -1;  // the frame's own number (a file's), when it is not the loop's k
  std::string phase;
  std::optional<Truth> truth;  // scoring only
  // The rover approach without rendered images: the target's pixels in the stereo pair,
  // projected from the true target through the exact cameras plus noise (the rendered
  // rover kinds track the target in images instead).
  std::optional<tracker::target::StereoPixels> stereo_px_simulated_from_truth;
};

// Tracking frame k: the kind's own Track when it has one, else the tracker's on the image.
template <typename R, typename T>
auto TrackAcquired(R& run, T& tracker, const AcquiredFrame& frame) {
  if constexpr (requires { run.Track(tracker, frame); }) {
    return run.Track(tracker, frame);
  } else {
    return tracker.Track(frame.image);
  }
}
template <typename R, typename T>
using TrackResultOf =
    decltype(TrackAcquired(std::declval<R&>(), std::declval<T&>(), std::declval<const AcquiredFrame&>()));

template <typename R, typename T>
concept TrackingRunKind = requires(R& run, int k, T& tracker, const TrackResultOf<R, T>& result,
                                   const FrameRecord& record) {
  // Frame k, or nothing when the run has no more frames.
  { run.Acquire(k, tracker) } -> std::same_as<std::expected<std::optional<AcquiredFrame>, core::Error>>;
  // After tracking: true to go on to the next frame.
  { run.Act(k, tracker, result, record) } -> std::same_as<std::expected<bool, core::Error>>;
};

// Scores the record's estimate against its truth, where it has one (seed 004's measure: %
// of the distance per axis, and for a pose, degrees per axis of est * true^-1); sets the
// distance (the truth's, else the estimate's).
void ScoreAgainstTruth(FrameRecord& f);

// The record of one tracked frame (errors against the truth where there is one), one
// overload per tracker result (a kind may add its own beside its result type).
FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::TrackResult& result, double track_ms);
// A point target carried by the pose estimate alone, with no image (dead reckoning): its
// position in the vehicle frame, never measured.
struct DeadReckonedPoint {
  core::Vec3 p_r = core::Vec3::Zero();
};
FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const DeadReckonedPoint& result, double track_ms);
// A stereo VO step: its motion r1Mr0 as the estimate (the pose of pair k-1's rig frame in
// pair k's), its covariance, NORMAL when it passed the failure test, else LOST (the
// prediction stands in).
FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::vo::VoUpdate& result, double track_ms);
FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::target::PointStereoUpdate& result,
                        double track_ms);
FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::target::VisualTargetUpdate& result,
                        double track_ms);

template <typename T, TrackingRunKind<T> R>
std::expected<std::vector<FrameRecord>, core::Error> RunTrackingLoop(R& run, T& tracker, int max_frames = 0) {
  std::vector<FrameRecord> records;
  for (int k = 0; max_frames <= 0 || k < max_frames; ++k) {
    auto frame = run.Acquire(k, tracker);
    if (!frame) return std::unexpected(frame.error());
    if (!*frame) break;
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = TrackAcquired(run, tracker, **frame);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    records.push_back(RecordFrame(k, **frame, result, ms));
    CountFrame();
    auto go_on = run.Act(k, tracker, result, records.back());
    if (!go_on) return std::unexpected(go_on.error());
    if (!*go_on || StopRequested()) break;  // a stop request ends the run after this frame, all of it recorded
  }
  return records;
}

// Health that is wrong: the tracker says NORMAL while its pose is off the
// truth by more than 1 % of the distance or 2 deg (the rotation only where oriented).
inline constexpr double kFalseConfidentPct = 1.0;
inline constexpr double kFalseConfidentDeg = 2.0;
// Seed 004 IV.B's accuracy on every tracked frame (|x|, |y| <= 0.08 %, |z| <= 0.5 % of the
// distance, every rotation axis <= 2 deg) and no frame NORMAL beyond 1 % / 2 deg: the
// rendezvous kinds' accuracy goal, as their reports' target rows state it.
bool MeetsSeedAccuracy(const std::vector<FrameRecord>& frames);
inline constexpr const char* kSeedAccuracyRule =
    "every frame tracked; over them x, y <= 0.08 %, z <= 0.5 %, rotation <= 2 deg; none NORMAL beyond 1 % / 2 deg";

bool FalseConfident(const FrameRecord& f);

// The one recorder: frames.csv's common columns (each kind may append its own), and the
// summary keys every run has (frames, tracked_frames, untracked_frames, model_switches, and
// over the tracked frames only ms_per_frame and, with ground truth, error; with ground
// truth false_confident_frames; a run without a tracked frame has no ms_per_frame or error).
std::string FrameCsvHeader();
std::string FrameCsvColumns(const FrameRecord& f);  // no line end: a kind appends its own
std::string FramesCsv(const std::vector<FrameRecord>& frames);
nlohmann::json TrackingSummaryJson(const std::vector<FrameRecord>& frames);
int ModelSwitches(const std::vector<FrameRecord>& frames);

}  // namespace homing::scenarios
