#include "homing/tracker/silhouette/silhouette_modality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "homing/tracker/edge/mesh_mask.hpp"
#include "homing/tracker/edge/moving_edge.hpp"

namespace homing::tracker::silhouette {
namespace {

constexpr int kTangentSpan = 3;  // contour points either side that give a site's tangent
constexpr int kBisections = 6;   // the outline to 2 px / 2^6
constexpr int kMinContourPoints = 12;
constexpr int kBackgroundMarginPx = 3;  // the mask is grown this much before the space around it is measured

// The mesh point seen through pixel q, where the ray hits the target.
std::optional<core::Vec3> PointAt(const core::Camera& camera, const models::RayScene& scene, const core::SE3& oMc,
                                  const core::Vec2& q) {
  const auto ray = camera.Unproject(q);
  if (!ray) return std::nullopt;
  const core::Vec3 origin_o = oMc * ray->origin;
  const core::Vec3 dir_o = (oMc.rotation() * ray->direction).normalized();
  const auto hit =
      scene.Intersect(origin_o.cast<float>(), dir_o.cast<float>(), 0.0f, std::numeric_limits<float>::infinity());
  if (!hit || hit->object != 0) return std::nullopt;
  return hit->point_o.cast<double>();
}

bool Inside(const cv::Mat& mask, const core::Vec2& p) {
  const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
  return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<std::uint8_t>(y, x) != 0;
}

}  // namespace

const core::OptionTable<SilhouetteParams>& SilhouetteFields() {
  static const core::OptionTable<SilhouetteParams> table = [] {
    core::OptionTable<SilhouetteParams> t;
    t.Real("noise_sigmas", &SilhouetteParams::noise_sigmas, 0.0, 100.0, "sigma",
           "the outline's step threshold, in standard deviations of the background's noise");
    t.Real("min_contrast", &SilhouetteParams::min_contrast, 0.1, 255.0, "grey/px", "... and at least this");
    return t;
  }();
  return table;
}

SilhouetteModality::SilhouetteModality(const edge::EdgeTrackerParams& band, const core::Camera& camera,
                                       const models::RayScene& scene, SilhouetteParams params)
    : band_(band), camera_(camera), scene_(&scene), params_(params) {}

std::vector<SilhouetteSite> SilhouetteModality::SampleOutline(const cv::Size& size, const core::SE3& cMo) const {
  return SampleOutline(edge::ProjectMeshMask(size, camera_, scene_->mesh(0), cMo), cMo);
}

std::vector<SilhouetteSite> SilhouetteModality::SampleOutline(const cv::Mat& mask, const core::SE3& cMo) const {
  const cv::Size size = mask.size();
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const core::SE3 oMc = cMo.Inverse();
  const int step = std::max(1, static_cast<int>(std::lround(band_.sample_step_px)));
  const double border = band_.border_px;
  std::vector<SilhouetteSite> sites;
  for (const std::vector<cv::Point>& c : contours) {
    const int n = static_cast<int>(c.size());
    if (n < kMinContourPoints) continue;
    for (int i = 0; i < n; i += step) {
      const cv::Point a = c[(i + n - kTangentSpan) % n], b = c[(i + kTangentSpan) % n];
      const core::Vec2 q(c[i].x, c[i].y);
      if (q.x() < border || q.y() < border || q.x() > size.width - 1 - border || q.y() > size.height - 1 - border)
        continue;
      core::Vec2 normal = core::Vec2(b.y - a.y, -(b.x - a.x)).normalized();
      if (!normal.allFinite()) continue;
      if (Inside(mask, q + 2.0 * normal)) normal = -normal;
      if (Inside(mask, q + 2.0 * normal)) continue;  // no side of it is background
      // The outline to a fraction of a pixel: the last point inside that still hits the mesh.
      core::Vec2 in = q, out = q + 2.0 * normal;
      auto p_in = PointAt(camera_, *scene_, oMc, in);
      if (!p_in) in = q - 0.5 * normal, p_in = PointAt(camera_, *scene_, oMc, in);
      if (!p_in || PointAt(camera_, *scene_, oMc, out)) continue;
      for (int k = 0; k < kBisections; ++k) {
        const core::Vec2 mid = 0.5 * (in + out);
        if (auto p = PointAt(camera_, *scene_, oMc, mid)) {
          in = mid, p_in = p;
        } else {
          out = mid;
        }
      }
      const auto px = camera_.ProjectPoint(cMo * *p_in);
      if (!px) continue;
      SilhouetteSite site;
      site.point_o = *p_in;
      site.pixel = *px;
      site.normal = normal;
      sites.push_back(site);
    }
  }
  return sites;
}

void SilhouetteModality::ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) {
  cv::Mat mask = edge::ProjectMeshMask(image.size(), camera_, scene_->mesh(0), cMo);
  sites_ = SampleOutline(mask, cMo);
  if (sites_.empty()) return;
  // The threshold from the noise of the space about the target (its projection grown a
  // little, so the outline's own blur is not taken for noise).
  const int k = 2 * kBackgroundMarginPx + 1;
  cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
  const edge::BackgroundLevels background = edge::MeasureBackground(image, mask);
  edge::EdgeTrackerParams search = band_;
  search.min_contrast = std::max(params_.min_contrast, params_.noise_sigmas * background.noise);
  for (SilhouetteSite& site : sites_) {
    const edge::EdgeProfileSearch s = edge::SearchEdgeProfile(image, site.pixel, site.normal, band_.search_range_px,
                                                              0.0, search, edge::kMaxEdgeHypotheses);
    site.observable = s.in_image && s.profile_range >= 2.0 * search.min_contrast;
    for (const edge::EdgeMatch& m : s.matches)
      if (m.contrast < 0.0) site.offsets_px[site.hypothesis_count++] = m.offset_px;  // bright inside, dark outside
    site.found = site.observable && site.hypothesis_count > 0;
  }
}

void SilhouetteModality::Linearize(const core::SE3& cMo, Eigen::VectorXd& r, PoseJacobian& J) const {
  const int n = CorrespondenceCount();
  r.resize(n);
  J.resize(n, 6);
  int k = 0;
  for (const SilhouetteSite& s : sites_) {
    if (!s.found) continue;
    Eigen::Matrix<double, 3, 6> J_pc;
    const core::Vec3 p_c = cMo.Act(s.point_o, &J_pc);
    const auto proj = camera_.Project(p_c);
    if (!proj) {
      r[k] = std::numeric_limits<double>::quiet_NaN();
      J.row(k).setZero();
    } else {
      const double projected = s.normal.dot(proj->pixel - s.pixel);
      double best = s.offsets_px[0];
      for (int h = 1; h < s.hypothesis_count; ++h)
        if (std::abs(projected - s.offsets_px[h]) < std::abs(projected - best)) best = s.offsets_px[h];
      r[k] = projected - best;
      J.row(k) = s.normal.transpose() * proj->J_pixel_point * J_pc;
    }
    ++k;
  }
}

int SilhouetteModality::CorrespondenceCount() const {
  return static_cast<int>(std::count_if(sites_.begin(), sites_.end(), [](const auto& s) { return s.found; }));
}

ModalityReport SilhouetteModality::Report() const {
  ModalityReport r;
  r.name = "silhouette";
  for (const SilhouetteSite& s : sites_) r.candidates += s.observable;
  r.dropped = static_cast<int>(sites_.size()) - r.candidates;
  r.used = CorrespondenceCount();
  r.found_fraction = r.candidates == 0 ? 0.0 : double(r.used) / r.candidates;
  r.anchors_pose = true;
  r.health_measure = false;  // it never decides a loss or a doubt: the band's edges do
  r.enough = true;
  return r;
}

ModalityEntry SilhouetteModalityEntry() {
  ModalityEntry e;
  e.name = "silhouette";
  e.summary = "the target's outline against a dark background, from its mesh (needs the target's mesh)";
  e.fields = SilhouetteFields().Fields();
  e.make = [](const ModalityBuild& b) -> std::expected<std::unique_ptr<Modality>, core::InputError> {
    auto params = SilhouetteFields().Apply(b.options, {}, "silhouette.");
    if (!params) return std::unexpected(params.error());
    if (b.scene == nullptr)
      return std::unexpected(core::FieldError("modalities", "silhouette needs the target's mesh (target.mesh)"));
    return std::make_unique<SilhouetteModality>(b.level.params, b.camera, *b.scene, *params);
  };
  return e;
}

}  // namespace homing::tracker::silhouette
