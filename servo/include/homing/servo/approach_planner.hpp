#pragma once
// The three approach phases of seed 004 (section I-B, IV.E): first translation (the
// target brought to the image centre while closing to the fly-around distance on the
// approach line), fly-around (to the docking-port axis), final translation (to the
// docking distance). Each phase has its desired pose cdMo and a switch criterion on the
// *tracked* pose (what the chaser knows): within the phase's tolerances for a few frames
// in a row. The planner also caps the servo's twist to the approach speeds.
#include <string>
#include <vector>

#include "homing/core/se3.hpp"

namespace homing::servo {

struct ApproachPhase {
  std::string name;
  core::SE3 cdMo;
  double tolerance_m = 0.004, tolerance_rad = 0.0175;
};

struct ApproachGeometry {
  double flyaround_distance_m = 0.62;
  double final_distance_m = 0.135;
  double approach_angle_rad = 0.35;  // of the first translation's line from the docking axis (+z_o)
  double waypoint_tolerance_m = 0.004, waypoint_tolerance_rad = 0.0175;
  double dock_tolerance_m = 0.0003, dock_tolerance_rad = 0.0026;
  int settle_frames = 3;  // frames in a row within tolerance to end a phase
};

// The camera `distance_m` from the target centre, `angle_rad` off the docking axis (+z_o)
// about y_o, looking at the centre (image y along -y_o).
core::SE3 CameraOnApproachLine(double distance_m, double angle_rad);

class ApproachPlanner {
 public:
  explicit ApproachPlanner(const ApproachGeometry& geometry);

  const ApproachPhase& phase() const { return phases_[index_]; }
  int phase_index() const { return static_cast<int>(index_); }
  const std::vector<ApproachPhase>& phases() const { return phases_; }
  bool done() const { return done_; }
  // After a frame: advances when the estimated pose has stayed within the phase's
  // tolerances for settle_frames frames in a row on which the tracker vouched for it
  // (`confident`: tracked, and not uncertain by its own covariance); returns true on the
  // frame a phase ends.
  bool Update(const core::SE3& cMo_estimated, bool confident);

 private:
  std::vector<ApproachPhase> phases_;
  std::size_t index_ = 0;
  int settled_ = 0, settle_frames_ = 3;
  bool done_ = false;
};

// Scales a camera twist uniformly (direction kept) so that |v| <= max_speed_m_s and
// |w| <= max_rotation_rad_s.
core::Twist LimitTwist(const core::Twist& v, double max_speed_m_s, double max_rotation_rad_s);

}  // namespace homing::servo
