#include "homing/tracker/edge/edge_modality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace homing::tracker::edge {
namespace {

constexpr double kNearPlaneM = 1e-3;  // sites closer to the camera plane are not sampled

struct Candidate {
  core::Vec3 a, b;
  int feature;
  bool chord = false;  // a piece of a circle: no corner at its ends
};

}  // namespace

EdgeModality::EdgeModality(models::LineModel model, EdgeTrackerParams params, core::Camera camera,
                           const models::RayScene* scene, int object)
    : model_(std::move(model)),
      params_(std::move(params)),
      camera_(std::move(camera)),
      scene_(scene),
      object_(object) {}

std::vector<EdgeSite> EdgeModality::SampleVisibleEdges(const core::SE3& cMo, double step_px) const {
  return Sample(cMo, step_px, false);
}

namespace {

// Back-face test with ViSP's angles of appearance and disappearance: a face gives edges
// once seen at less than face_appear_deg from its normal, and until seen at more than
// face_disappear_deg (the hysteresis keeps edges from flickering). A face seen edge-on
// puts its far edges onto its near ones, where they would match the wrong image edge. A
// face edge (a point pair) is a candidate if one of its faces is visible.
std::map<std::pair<int, int>, bool> FaceEdgesInFront(const models::LineModel& model, const core::Vec3& eye_o,
                                                     const EdgeTrackerParams& params, std::vector<bool>& face_visible,
                                                     bool update_face_state) {
  const double cos_appear = std::cos(params.face_appear_deg * std::numbers::pi / 180.0);
  const double cos_disappear = std::cos(params.face_disappear_deg * std::numbers::pi / 180.0);
  face_visible.resize(model.faces.size(), false);
  std::map<std::pair<int, int>, bool> edge_front;
  const auto& P = model.points;
  for (std::size_t fi = 0; fi < model.faces.size(); ++fi) {
    const auto& f = model.faces[fi];
    const core::Vec3 n = (P[f.points[1]] - P[f.points[0]]).cross(P[f.points[2]] - P[f.points[0]]);
    const core::Vec3 view = eye_o - P[f.points[0]];
    const double c = n.dot(view) / std::max(1e-300, n.norm() * view.norm());
    const bool front = face_visible[fi] ? c > cos_disappear : c > cos_appear;
    if (update_face_state) face_visible[fi] = front;
    for (std::size_t i = 0; i < f.points.size(); ++i) {
      const int a = f.points[i], b = f.points[(i + 1) % f.points.size()];
      auto& flag = edge_front[{std::min(a, b), std::max(a, b)}];
      flag = flag || front;
    }
  }
  return edge_front;
}

// Standalone lines and circles (chords of 5 deg) always are candidates (the ray scene
// decides); face edges when in front; contour edges where on the silhouette seen from eye_o
// (the silhouette at the predicted pose). Features are numbered lines, face
// edges, circles, contour edges.
std::vector<Candidate> EdgeCandidates(const models::LineModel& model,
                                      const std::map<std::pair<int, int>, bool>& edge_front, const core::Vec3& eye_o) {
  std::vector<Candidate> candidates;
  int feature = 0;
  for (const auto& l : model.lines) candidates.push_back({model.points[l.p1], model.points[l.p2], feature++});
  for (const auto& [key, front] : edge_front) {
    if (front) candidates.push_back({model.points[key.first], model.points[key.second], feature});
    ++feature;
  }
  for (const auto& c : model.circles) {
    const core::Vec3 o = model.points[c.center];
    const core::Vec3 u = (model.points[c.p1] - o).normalized();
    core::Vec3 v = model.points[c.p2] - o;
    v = (v - v.dot(u) * u).normalized();
    for (int k = 0; k < 72; ++k) {
      const double a0 = 2 * std::numbers::pi * k / 72, a1 = 2 * std::numbers::pi * (k + 1) / 72;
      candidates.push_back({o + c.radius_m * (std::cos(a0) * u + std::sin(a0) * v),
                            o + c.radius_m * (std::cos(a1) * u + std::sin(a1) * v), feature, true});
    }
    ++feature;
  }
  const auto& P = model.points;
  for (const auto& e : model.contour_edges) {
    if (models::OnSilhouette(P[e.p1], P[e.p2], P[e.q1], P[e.q2], eye_o))
      candidates.push_back({P[e.p1], P[e.p2], feature});
    ++feature;
  }
  return candidates;
}

}  // namespace

std::vector<EdgeSite> EdgeModality::Sample(const core::SE3& cMo, double step_px, bool update_face_state) const {
  const core::Vec3 eye_o = cMo.Inverse().translation();
  const auto candidates =
      EdgeCandidates(model_, FaceEdgesInFront(model_, eye_o, params_, face_visible_, update_face_state), eye_o);
  std::vector<EdgeSite> sites;
  // Sites of one circle are spread over its chords: keep the running arc length.
  std::map<int, double> carried;
  for (const Candidate& c : candidates) {
    const core::Vec3 ca = cMo * c.a, cb = cMo * c.b;
    if (ca.z() < kNearPlaneM && cb.z() < kNearPlaneM) continue;
    const auto pa =
        camera_.ProjectPoint(ca.z() < kNearPlaneM ? ca + (cb - ca) * ((kNearPlaneM - ca.z()) / (cb.z() - ca.z())) : ca);
    const auto pb =
        camera_.ProjectPoint(cb.z() < kNearPlaneM ? cb + (ca - cb) * ((kNearPlaneM - cb.z()) / (ca.z() - cb.z())) : cb);
    if (!pa || !pb) continue;
    const double length = (*pb - *pa).norm();
    double& offset = carried[c.feature];
    // A segment projected far longer than the image (a 10 km circle in a .cao) would be
    // stepped site by site off the image for minutes: its sites thin out beyond a few
    // image perimeters' worth, which no segment that fits the image reaches.
    const double max_sites = 4.0 * (camera_.width_px() + camera_.height_px()) / step_px;
    const double step = std::max(step_px, length / max_sites);
    AddSites(c.a, c.b, c.feature, c.chord, length, step - std::min(offset, step), step, cMo, eye_o, sites);
    offset = length > 0 ? std::fmod(offset + length, step) : offset;
  }
  return sites;
}

void EdgeModality::AddSites(const core::Vec3& a, const core::Vec3& b, int feature, bool chord, double length_px,
                            double first_px, double step_px, const core::SE3& cMo, const core::Vec3& eye_o,
                            std::vector<EdgeSite>& sites) const {
  const models::Vec3f eye_f = eye_o.cast<float>();
  const double border = params_.border_px;
  const double end_margin_px = params_.mask_half_length_px + 3.0;
  for (double s_px = first_px; s_px < length_px; s_px += step_px) {
    // Near a segment's end the mask and the subpixel window reach the adjoining edge of
    // the corner and bias the match; sites come and go there as the projection grows,
    // which would make the pose error jump with the sampling.
    if (!chord && (s_px < end_margin_px || s_px > length_px - end_margin_px)) continue;
    const core::Vec3 X = a + s_px / length_px * (b - a);
    const core::Vec3 p_c = cMo * X;
    if (p_c.z() < kNearPlaneM) continue;
    const auto proj = camera_.Project(p_c);
    if (!proj) continue;
    const core::Vec2 px = proj->pixel;
    if (px.x() < border || px.y() < border || px.x() > camera_.width_px() - 1 - border ||
        px.y() > camera_.height_px() - 1 - border) {
      continue;
    }
    // The image tangent from the projection Jacobian (exact under distortion).
    const core::Vec2 tangent = (proj->J_pixel_point * (cMo.rotation() * (b - a))).normalized();
    if (!tangent.allFinite()) continue;
    if (scene_ != nullptr && !scene_->Visible(eye_f, X.cast<float>())) continue;
    EdgeSite site;
    site.point_o = X;
    site.pixel = px;
    site.normal = core::Vec2(-tangent.y(), tangent.x());
    site.feature = feature;
    sites.push_back(site);
  }
}

void EdgeModality::ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) {
  sites_ = Sample(cMo, params_.sample_step_px, true);
  // Moving-edge search, with each feature's last contrast as the expectation.
  for (EdgeSite& site : sites_) {
    const auto it = feature_contrast_.find(site.feature);
    const EdgeProfileSearch search =
        SearchEdgeProfile(image, site.pixel, site.normal, params_.search_range_px,
                          it == feature_contrast_.end() ? 0.0 : it->second, params_, params_.hypotheses);
    site.observable = Observable(search, params_);
    const auto& matches = search.matches;
    if (matches.empty()) continue;
    site.found = true;
    site.hypothesis_count = static_cast<int>(matches.size());
    std::copy(matches.begin(), matches.end(), site.hypotheses.begin());
    site.match = site.pixel + matches.front().offset_px * site.normal;
    site.contrast = matches.front().contrast;
  }
}

namespace {

// The hypothesis of `s` nearest the edge projected at the current pose, as its residual.
int NearestHypothesis(const EdgeSite& s, double projected_offset_px) {
  int best = 0;
  for (int h = 1; h < s.hypothesis_count; ++h) {
    if (std::abs(projected_offset_px - s.hypotheses[h].offset_px) <
        std::abs(projected_offset_px - s.hypotheses[best].offset_px)) {
      best = h;
    }
  }
  return best;
}

}  // namespace

void EdgeModality::EndFrame(const cv::Mat& /*image*/, const core::SE3& cMo) {
  std::map<int, std::vector<double>> contrasts;
  for (EdgeSite& s : sites_) {
    if (!s.found) continue;
    const auto proj = camera_.ProjectPoint(cMo * s.point_o);
    if (!proj) continue;
    const int h = NearestHypothesis(s, s.normal.dot(*proj - s.pixel));
    s.match = s.pixel + s.hypotheses[h].offset_px * s.normal;
    s.contrast = s.hypotheses[h].contrast;
    contrasts[s.feature].push_back(s.contrast);
  }
  for (auto& [f, list] : contrasts) {
    std::nth_element(list.begin(), list.begin() + list.size() / 2, list.end());
    feature_contrast_[f] = list[list.size() / 2];
  }
}

void EdgeModality::Linearize(const core::SE3& cMo, Eigen::VectorXd& r, PoseJacobian& J) const {
  const int n = found_count();
  r.resize(n);
  J.resize(n, 6);
  int k = 0;
  for (const EdgeSite& s : sites_) {
    if (!s.found) continue;
    Eigen::Matrix<double, 3, 6> J_pc;
    const core::Vec3 p_c = cMo.Act(s.point_o, &J_pc);
    const auto proj = camera_.Project(p_c);
    if (!proj) {  // the point went behind the camera: no value here (see Modality::Linearize)
      r[k] = std::numeric_limits<double>::quiet_NaN();
      J.row(k).setZero();
    } else {
      // Seed 004 eq. 1: the distance from the match to the projected edge, along its
      // normal; the match is the site's hypothesis nearest that projection.
      const double projected = s.normal.dot(proj->pixel - s.pixel);
      r[k] = projected - s.hypotheses[NearestHypothesis(s, projected)].offset_px;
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

int EdgeModality::observable_count() const {
  int n = 0;
  for (const auto& s : sites_) n += s.observable;
  return n;
}

ModalityReport EdgeModality::Report() const {
  ModalityReport r{
      .name = "edge", .candidates = observable_count(), .used = found_count(), .found_fraction = FoundFraction()};
  r.enough = r.found_fraction >= params_.min_valid_fraction;
  r.anchors_pose = true;
  r.dropped = static_cast<int>(sites_.size()) - r.candidates;
  return r;
}

double EdgeModality::FoundFraction() const {
  const int observable = observable_count();
  return observable == 0 ? 0.0 : double(found_count()) / observable;
}

double EdgeModality::MatchedFraction() const {
  return sites_.empty() ? 0.0 : double(found_count()) / double(sites_.size());
}

}  // namespace homing::tracker::edge
