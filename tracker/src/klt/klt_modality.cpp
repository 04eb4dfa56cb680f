#include "homing/tracker/klt/klt_modality.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace homing::tracker::klt {
namespace {

cv::Mat To8Bit(const cv::Mat& image) {
  if (image.depth() == CV_8U) return image;
  cv::Mat out;
  image.convertTo(out, CV_8U);
  return out;
}

}  // namespace

std::expected<void, core::InputError> KltParams::Validate() const {
  // The ranges are declared once, with the fields (KltFields, klt_entry.cpp).
  if (auto ok = KltFields().CheckValues(*this); !ok) return std::unexpected(ok.error());
  if (window_px % 2 == 0)
    return std::unexpected(core::FieldError("window_px", fmt::format("must be odd (got {})", window_px)));
  return estimator.Validate();
}

KltModality::KltModality(KltParams params, core::Camera camera, std::shared_ptr<const models::RayScene> scene)
    : params_(std::move(params)), camera_(std::move(camera)), scene_(std::move(scene)) {}

void KltModality::Reset() {
  points_.clear();
  tracked_.clear();
  tracked_this_frame_ = false;
  previous_.release();
  detected_ = 0;
}

void KltModality::ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) {
  // Once per frame, from the last frame: a second correspondence iteration (from a better
  // pose) keeps these tracks; Lucas-Kanade on a pyramid hardly depends on its initial flow,
  // and tracking again would double the modality's cost.
  if (tracked_this_frame_) return;
  tracked_this_frame_ = true;
  tracked_.clear();
  if (previous_.empty() || points_.empty()) return;
  const cv::Mat current = To8Bit(image);
  // The prediction is the initial flow: each point's projection at the predicted pose.
  std::vector<cv::Point2f> from, to;
  for (const KltPoint& p : points_) {
    from.emplace_back(float(p.pixel.x()), float(p.pixel.y()));
    const auto predicted = camera_.ProjectPoint(cMo * p.point_o);
    to.push_back(predicted ? cv::Point2f(float(predicted->x()), float(predicted->y())) : from.back());
  }
  std::vector<unsigned char> status, back_status;
  std::vector<float> error;
  const cv::Size window(params_.window_px, params_.window_px);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  cv::calcOpticalFlowPyrLK(previous_, current, from, to, status, error, window, params_.pyramid_levels, stop,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  // Forward-backward check: a good track, followed back, returns to where it started.
  std::vector<cv::Point2f> back = from;
  cv::calcOpticalFlowPyrLK(current, previous_, to, back, back_status, error, window, params_.pyramid_levels, stop,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  const double fb2 = params_.forward_backward_px * params_.forward_backward_px;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const core::Vec2 pixel(to[i].x, to[i].y);
    const double dx = back[i].x - from[i].x, dy = back[i].y - from[i].y;
    if (!status[i] || !back_status[i] || dx * dx + dy * dy > fb2 || !camera_.InImage(pixel, 1.0)) continue;
    tracked_.push_back({points_[i].point_o, pixel});
  }
}

void KltModality::Linearize(const core::SE3& cMo, Eigen::VectorXd& r, PoseJacobian& J) const {
  r.resize(2 * tracked_.size());
  J.resize(2 * tracked_.size(), 6);
  for (std::size_t i = 0; i < tracked_.size(); ++i) {
    Eigen::Matrix<double, 3, 6> J_pc;
    const core::Vec3 p_c = cMo.Act(tracked_[i].point_o, &J_pc);
    const auto proj = camera_.Project(p_c);
    if (!proj) {  // behind the camera: no value here
      r.segment<2>(2 * i).setConstant(std::numeric_limits<double>::quiet_NaN());
      J.middleRows<2>(2 * i).setZero();
      continue;
    }
    r.segment<2>(2 * i) = proj->pixel - tracked_[i].pixel;
    J.middleRows<2>(2 * i) = proj->J_pixel_point * J_pc;
  }
}

void KltModality::EndFrame(const cv::Mat& image, const core::SE3& cMo) {
  tracked_this_frame_ = false;
  const cv::Mat current = To8Bit(image);
  points_.clear();
  const core::SE3 oMc = cMo.Inverse();
  for (const KltPoint& p : tracked_) {
    const auto proj = camera_.ProjectPoint(cMo * p.point_o);
    if (!proj || (*proj - p.pixel).norm() > params_.max_residual_px) continue;
    if (!params_.reproject_every_frame) {
      points_.push_back(p);
    } else if (const auto p_o = BackProject(p.pixel, oMc, false)) {
      points_.push_back({*p_o, p.pixel});
    }
  }
  if (points_.size() < params_.redetect_fraction * detected_ || detected_ == 0) Detect(current, cMo);
  previous_ = current.clone();
}

ModalityReport KltModality::Report() const {
  ModalityReport r{.name = "klt", .candidates = detected_, .used = static_cast<int>(tracked_.size())};
  r.found_fraction = detected_ > 0 ? double(r.used) / detected_ : 0.0;
  r.enough = r.used >= 6;  // six residual pairs over-determine the six DOF
  return r;
}

std::optional<core::Vec3> KltModality::BackProject(const core::Vec2& pixel, const core::SE3& oMc,
                                                   bool check_border) const {
  // The scene is the target in its object frame (its parts may be objects of their own,
  // so the hit point is taken along the ray, not from the part's frame).
  core::Vec3 point_o = core::Vec3::Zero();
  auto hit_at = [&](const core::Vec2& px) -> std::optional<models::RayHit> {
    const auto ray = camera_.Unproject(px);
    if (!ray) return std::nullopt;
    const core::Vec3 origin_o = oMc * ray->origin;
    const core::Vec3 dir_o = (oMc.rotation() * ray->direction).normalized();
    auto hit = scene_->Intersect(origin_o.cast<float>(), dir_o.cast<float>(), 0.0f, 1e6f);
    if (hit) point_o = origin_o + double(hit->t) * dir_o;
    return hit;
  };
  const auto centre = hit_at(pixel);
  if (!centre) return std::nullopt;
  const core::Vec3 centre_o = point_o;
  if (!check_border) return centre_o;
  // Away from silhouettes and depth steps: the neighbours hit the same surface within
  // a few per cent of the range (a point on a rim would track the background).
  const double b = params_.mask_border_px;
  for (const core::Vec2& offset : {core::Vec2(b, 0), core::Vec2(-b, 0), core::Vec2(0, b), core::Vec2(0, -b)}) {
    const auto n = hit_at(pixel + offset);
    if (!n || std::abs(n->t - centre->t) > 0.05f * centre->t) return std::nullopt;
  }
  return centre_o;
}

void KltModality::Detect(const cv::Mat& image8, const core::SE3& cMo) {
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(image8, corners, params_.max_points, params_.quality, params_.min_distance_px, cv::noArray(),
                          3, false);
  const core::SE3 oMc = cMo.Inverse();
  std::vector<KltPoint> fresh = points_;
  for (const cv::Point2f& c : corners) {
    const core::Vec2 pixel(c.x, c.y);
    bool near_existing = false;
    for (const KltPoint& p : points_)
      near_existing = near_existing || (p.pixel - pixel).norm() < params_.min_distance_px;
    if (near_existing) continue;
    if (const auto p_o = BackProject(pixel, oMc, true)) fresh.push_back({*p_o, pixel});
  }
  points_ = std::move(fresh);
  detected_ = static_cast<int>(points_.size());
}

}  // namespace homing::tracker::klt
