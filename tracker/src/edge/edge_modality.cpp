#include "homing/tracker/edge/edge_modality.hpp"

#include <cmath>
#include <map>
#include <numbers>

#include "homing/tracker/edge/moving_edge.hpp"

namespace homing::tracker::edge {
namespace {

constexpr double kNearPlaneM = 1e-3;  // sites closer to the camera plane are not sampled

struct Candidate {
  core::Vec3 a, b;
  int feature;
};

}  // namespace

EdgeModality::EdgeModality(models::LineModel model, EdgeTrackerParams params, const models::RayScene* scene, int object)
    : model_(std::move(model)), params_(std::move(params)), scene_(scene), object_(object) {}

void EdgeModality::ComputeCorrespondences(const cv::Mat& image, const core::PinholeCamera& camera,
                                          const core::SE3& cMo) {
  sites_.clear();
  const core::Vec3 eye_o = cMo.Inverse().translation();
  // Back-face test: a face edge is a candidate if one of its faces looks at the camera;
  // standalone lines and circles always are (the ray scene decides).
  std::map<std::pair<int, int>, bool> edge_front;
  for (const auto& f : model_.faces) {
    const auto& P = model_.points;
    const core::Vec3 n = (P[f.points[1]] - P[f.points[0]]).cross(P[f.points[2]] - P[f.points[0]]);
    const bool front = n.dot(eye_o - P[f.points[0]]) > 0.0;
    for (std::size_t i = 0; i < f.points.size(); ++i) {
      const int a = f.points[i], b = f.points[(i + 1) % f.points.size()];
      auto& flag = edge_front[{std::min(a, b), std::max(a, b)}];
      flag = flag || front;
    }
  }
  std::vector<Candidate> candidates;
  int feature = 0;
  for (const auto& l : model_.lines) candidates.push_back({model_.points[l.p1], model_.points[l.p2], feature++});
  for (const auto& [key, front] : edge_front) {
    if (front) candidates.push_back({model_.points[key.first], model_.points[key.second], feature});
    ++feature;
  }
  for (const auto& c : model_.circles) {  // chords of 5 deg
    const core::Vec3 o = model_.points[c.center];
    const core::Vec3 u = (model_.points[c.p1] - o).normalized();
    core::Vec3 v = model_.points[c.p2] - o;
    v = (v - v.dot(u) * u).normalized();
    for (int k = 0; k < 72; ++k) {
      const double a0 = 2 * std::numbers::pi * k / 72, a1 = 2 * std::numbers::pi * (k + 1) / 72;
      candidates.push_back({o + c.radius_m * (std::cos(a0) * u + std::sin(a0) * v),
                            o + c.radius_m * (std::cos(a1) * u + std::sin(a1) * v), feature});
    }
    ++feature;
  }
  const models::Vec3f eye_f = eye_o.cast<float>();
  const double border = params_.border_px;
  // Sites of one circle are spread over its chords: keep the running arc length.
  std::map<int, double> carried;
  for (const Candidate& c : candidates) {
    const core::Vec3 ca = cMo * c.a, cb = cMo * c.b;
    if (ca.z() < kNearPlaneM && cb.z() < kNearPlaneM) continue;
    const auto pa =
        camera.ProjectPoint(ca.z() < kNearPlaneM ? ca + (cb - ca) * ((kNearPlaneM - ca.z()) / (cb.z() - ca.z())) : ca);
    const auto pb =
        camera.ProjectPoint(cb.z() < kNearPlaneM ? cb + (ca - cb) * ((kNearPlaneM - cb.z()) / (ca.z() - cb.z())) : cb);
    if (!pa || !pb) continue;
    const double length = (*pb - *pa).norm();
    double& offset = carried[c.feature];
    for (double s_px = params_.sample_step_px - offset; s_px < length; s_px += params_.sample_step_px) {
      const double s = s_px / length;
      const core::Vec3 X = c.a + s * (c.b - c.a);
      const core::Vec3 Xc = cMo * X;
      if (Xc.z() < kNearPlaneM) continue;
      const auto proj = camera.Project(Xc);
      if (!proj) continue;
      const core::Vec2 px = proj->pixel;
      if (px.x() < border || px.y() < border || px.x() > camera.width_px - 1 - border ||
          px.y() > camera.height_px - 1 - border) {
        continue;
      }
      // The image tangent from the projection Jacobian (exact under distortion).
      const core::Vec2 tangent = (proj->J_pixel_point * (cMo.rotation() * (c.b - c.a))).normalized();
      if (!tangent.allFinite()) continue;
      if (scene_ != nullptr && !scene_->Visible(eye_f, X.cast<float>())) continue;
      EdgeSite site;
      site.point_o = X;
      site.pixel = px;
      site.normal = core::Vec2(-tangent.y(), tangent.x());
      site.feature = c.feature;
      sites_.push_back(site);
    }
    offset = length > 0 ? std::fmod(offset + length, params_.sample_step_px) : offset;
  }
  // Moving-edge search, with each feature's last contrast as the expectation.
  std::map<int, std::vector<double>> contrasts;
  for (EdgeSite& site : sites_) {
    const auto it = feature_contrast_.find(site.feature);
    const auto m = SearchMovingEdge(image, site.pixel, site.normal, params_.search_range_px,
                                    it == feature_contrast_.end() ? 0.0 : it->second, params_);
    if (!m) continue;
    site.found = true;
    site.match = site.pixel + m->offset_px * site.normal;
    site.contrast = m->contrast;
    contrasts[site.feature].push_back(m->contrast);
  }
  for (auto& [f, list] : contrasts) {
    std::nth_element(list.begin(), list.begin() + list.size() / 2, list.end());
    feature_contrast_[f] = list[list.size() / 2];
  }
}

void EdgeModality::Linearize(const core::PinholeCamera& camera, const core::SE3& cMo, Eigen::VectorXd& r,
                             Eigen::Matrix<double, Eigen::Dynamic, 6>& J) const {
  const int n = found_count();
  r.resize(n);
  J.resize(n, 6);
  int k = 0;
  for (const EdgeSite& s : sites_) {
    if (!s.found) continue;
    Eigen::Matrix<double, 3, 6> J_pc;
    const core::Vec3 Xc = cMo.Act(s.point_o, &J_pc);
    const auto proj = camera.Project(Xc);
    if (!proj) {  // the point went behind the camera: no information, weight 0 in effect
      r[k] = 0.0;
      J.row(k).setZero();
    } else {
      // Seed 004 eq. 1: the distance from the match to the projected edge, along its normal.
      r[k] = s.normal.dot(proj->pixel - s.match);
      J.row(k) = s.normal.transpose() * proj->J_pixel_point * J_pc;
    }
    ++k;
  }
}

int EdgeModality::found_count() const {
  int n = 0;
  for (const auto& s : sites_) n += s.found;
  return n;
}

double EdgeModality::FoundFraction() const { return sites_.empty() ? 0.0 : double(found_count()) / sites_.size(); }

}  // namespace homing::tracker::edge
