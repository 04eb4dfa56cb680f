#pragma once
// The rover's point-target update (seed 001 sections 4.2 and 4.6): triangulate the
// target from a left/right pixel pair through the stop's CAHVOR models, check the
// distance against the prediction from the pose estimate (loss criterion 3) and, in a
// fixed (site) frame, the cumulative correction since the designation (criterion 4),
// both tolerances recomputed at every update (Fig. 5), and run core's fault-protection
// state machine (NORMAL, LOST for up to N updates, FAILED). Where the pixels come from
// (an image tracker, or a measurement simulated from the truth) is the caller's; the
// caller's own loss criteria (NCC and stereo scores) arrive as a named non-observation.
#include <optional>
#include <string>

#include "homing/core/placed_camera.hpp"
#include "homing/core/stereo.hpp"
#include "homing/core/tracker_state.hpp"
#include "homing/core/types.hpp"

namespace homing::tracker::target {

struct PointStereoParams {
  double pixel_sigma_px = 0.2;            // of each tracked pixel coordinate, 1 sigma
  double distance_tolerance_sigma = 3.0;  // the loss criterion's width
  // The odometry's unseen slip per metre commanded: its mean and 1-sigma spread.
  double slip_mean = 0.05;
  double slip_sigma = 0.02;
  // Criterion 4 (only where the frame is fixed, e.g. the site frame): the correction of
  // the target since its designation may not exceed the designation's own stereo error
  // plus the odometry's unseen slip over the whole drive, each at this many sigma.
  bool cumulative_check = false;
  double cumulative_tolerance_sigma = 3.0;
  core::TrackerStateParams state;
};

struct StereoPixels {
  core::Vec2 left_px, right_px;
};

// What a stop observed: the target's pixels and the stop's camera models (rover frame);
// eq. 1's baseline and focal length are the models' own.
struct StereoObservation {
  core::PlacedCamera left_r, right_r;
  StereoPixels pixels;
};

struct PointStereoUpdate {
  bool target_found = false;
  core::TrackerStatus status;
  core::Vec3 p_r = core::Vec3::Zero();  // target in the rover frame: measured if found, else predicted
  core::Mat3 covariance = core::Mat3::Zero();
  double distance_m = 0.0;   // horizontal distance of p_r from the frame's origin
  double tolerance_m = 0.0;  // the distance tolerance of this update (0 without a measurement)
  std::string loss;          // why the target was not found ("" when found)
};

class PointStereoTracker {
 public:
  // The designation's range seeds the first tolerance (seed 001 section 3).
  PointStereoTracker(const PointStereoParams& params, double designation_range_m,
                     const core::Vec3& designated_p = core::Vec3::Zero())
      : params_(params),
        last_fix_range_m_(designation_range_m),
        designation_range_m_(designation_range_m),
        designated_p_(designated_p) {}

  // One update at a stop; no observation when the image tracker found nothing.
  // no_observation names the caller's reason when there is none.
  PointStereoUpdate Update(const std::optional<StereoObservation>& observed, const core::Vec3& predicted_p_r,
                           std::string no_observation = "no image match");
  // The rover drove commanded_m since the last update (the odometry's distance).
  void Drove(double commanded_m) { driven_since_fix_m_ += commanded_m, driven_total_m_ += commanded_m; }
  const core::TrackerStatus& status() const { return status_; }

 private:
  PointStereoUpdate Lost(PointStereoUpdate u, std::string why);

  PointStereoParams params_;
  core::TrackerStatus status_;
  double last_fix_range_m_;          // range of the last accepted stereo measurement
  double driven_since_fix_m_ = 0.0;  // commanded travel since then
  double designation_range_m_;
  core::Vec3 designated_p_;
  double driven_total_m_ = 0.0;
};

}  // namespace homing::tracker::target
