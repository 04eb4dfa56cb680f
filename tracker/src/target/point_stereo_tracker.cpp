#include "homing/tracker/target/point_stereo_tracker.hpp"

#include <cmath>

namespace homing::tracker::target {

PointStereoUpdate PointStereoTracker::Lost(PointStereoUpdate u, std::string why) {
  u.target_found = false;
  u.loss = std::move(why);
  status_ = core::UpdateTrackerStatus(status_, false, params_.state);
  u.status = status_;
  return u;
}

PointStereoUpdate PointStereoTracker::Update(const std::optional<StereoObservation>& observed,
                                             const core::Vec3& predicted_p_r, std::string no_observation) {
  PointStereoUpdate u;
  u.p_r = predicted_p_r;
  u.distance_m = predicted_p_r.head<2>().norm();
  if (!observed) return Lost(u, std::move(no_observation));
  const StereoPixels& px = observed->pixels;
  const auto measured =
      core::TriangulatePixels(observed->left_r, px.left_px, observed->right_r, px.right_px, params_.pixel_sigma_px);
  if (!measured) return Lost(u, "stereo: " + measured.error());
  // Seed 001 loss criterion 3: the 3-sigma stereo range errors of this and of the last
  // accepted measurement (eq. 1 with 1 px is 3 sigma) and the slip the odometry cannot
  // see since that measurement, bounded by its mean plus three sigma.
  const core::Vec3 C = observed->left_r.Center();
  const double baseline_m = (observed->right_r.Center() - C).norm(), focal_px = observed->left_r.model.FocalPx();
  const double stereo_now = core::StereoRangeError(measured->range_m, baseline_m, focal_px, 1.0);
  const double stereo_prev = core::StereoRangeError(last_fix_range_m_, baseline_m, focal_px, 1.0);
  const double k = params_.distance_tolerance_sigma / 3.0;
  const double odometry_bound = (params_.slip_mean + 3.0 * params_.slip_sigma) * driven_since_fix_m_;
  u.tolerance_m = std::hypot(k * stereo_now, k * stereo_prev, odometry_bound);
  // The correction along the line of sight: measured against predicted range from the
  // left camera (the frame may be the rover's or the site's).
  if (std::abs((measured->point - C).norm() - (predicted_p_r - C).norm()) > u.tolerance_m) {
    return Lost(u, "distance tolerance");
  }
  const double distance = measured->point.head<2>().norm();
  if (params_.cumulative_check) {  // criterion 4
    const double s = params_.cumulative_tolerance_sigma / 3.0;
    const double designation = core::StereoRangeError(designation_range_m_, baseline_m, focal_px, 1.0);
    const double slip = (params_.slip_mean + 3.0 * params_.slip_sigma) * driven_total_m_;
    if ((measured->point - designated_p_).norm() > std::hypot(s * designation, slip)) {
      return Lost(u, "cumulative tolerance");
    }
  }
  last_fix_range_m_ = measured->range_m;
  driven_since_fix_m_ = 0.0;
  status_ = core::UpdateTrackerStatus(status_, true, params_.state);
  u.target_found = true;
  u.status = status_;
  u.p_r = measured->point;
  u.covariance = measured->covariance;
  u.distance_m = distance;
  return u;
}

}  // namespace homing::tracker::target
