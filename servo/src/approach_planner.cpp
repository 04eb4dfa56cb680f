#include "homing/servo/approach_planner.hpp"

#include <algorithm>
#include <cmath>

#include "homing/core/look_at.hpp"

namespace homing::servo {

core::SE3 CameraOnApproachLine(double distance_m, double angle_rad) {
  return core::LookAt(distance_m * core::Vec3(std::sin(angle_rad), 0, std::cos(angle_rad)), core::Vec3::Zero(),
                      core::Vec3(0, 1, 0))
      .Inverse();
}

ApproachPlanner::ApproachPlanner(const ApproachGeometry& g) : settle_frames_(g.settle_frames) {
  phases_ = {
      {"first_translation", CameraOnApproachLine(g.flyaround_distance_m, g.approach_angle_rad), g.waypoint_tolerance_m,
       g.waypoint_tolerance_rad},
      {"fly_around", CameraOnApproachLine(g.flyaround_distance_m, 0.0), g.waypoint_tolerance_m,
       g.waypoint_tolerance_rad},
      {"final_translation", CameraOnApproachLine(g.final_distance_m, 0.0), g.dock_tolerance_m, g.dock_tolerance_rad},
  };
}

bool ApproachPlanner::Update(const core::SE3& cMo, bool confident) {
  if (done_) return false;
  const ApproachPhase& p = phases_[index_];
  const core::PoseError e = core::PoseDifference(cMo, p.cdMo);
  settled_ = confident && e.translation_m < p.tolerance_m && e.rotation_rad < p.tolerance_rad ? settled_ + 1 : 0;
  if (settled_ < settle_frames_) return false;
  settled_ = 0;
  if (index_ + 1 == phases_.size()) {
    done_ = true;
  } else {
    ++index_;
  }
  return true;
}

core::Twist LimitTwist(const core::Twist& v, double max_speed, double max_rotation) {
  const double scale = std::min(
      {1.0, max_speed / std::max(1e-300, v.head<3>().norm()), max_rotation / std::max(1e-300, v.tail<3>().norm())});
  return v * scale;
}

}  // namespace homing::servo
