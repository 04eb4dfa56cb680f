#include "homing/tracker/edge/acquisition.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "homing/core/so3.hpp"

namespace homing::tracker::edge {
namespace {

using core::SE3;
using core::Vec2;
using core::Vec3;

// Refined hypotheses differ by this attitude or this fraction of the range: neighbours in
// one wrong basin would all refine to the same wrong pose.
constexpr double kDistinctAttitudeRad = 10.0 * core::kDeg;
constexpr double kDistinctRange = 0.05;
constexpr double kFitStepPx = 4.0;              // site spacing when scoring a refined pose
constexpr double kReverseRankedFraction = 0.2;  // of the hypotheses, ranked both ways

double RadicalInverse(int i, int base) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= base) f /= base, r += f * (i % base);
  return r;
}

// Rotation vectors filling the ball of radius max_rad evenly (a Halton sequence in the
// cube, those outside the ball skipped), the identity first.
std::vector<Vec3> AttitudeBall(int samples, double max_rad) {
  std::vector<Vec3> out{Vec3::Zero()};
  for (int i = 1; static_cast<int>(out.size()) <= samples; ++i) {
    const Vec3 v(2 * RadicalInverse(i, 2) - 1, 2 * RadicalInverse(i, 3) - 1, 2 * RadicalInverse(i, 5) - 1);
    if (v.norm() <= 1.0) out.push_back(max_rad * v);
  }
  return out;
}

struct Hypothesis {
  SE3 cMo;
  double score = 0.0;
};

// The target moved in the image by shift_px: the translation turned onto the shifted bearing.
SE3 Shifted(const SE3& cMo, const core::Camera& camera, const Vec2& shift_px) {
  const auto centre = camera.ProjectPoint(cMo.translation());
  if (!centre) return cMo;
  const auto ray = camera.Unproject(*centre + shift_px);
  if (!ray) return cMo;
  return SE3(cMo.rotation(), cMo.translation().norm() * ray->direction.normalized());
}

// The hypothesis' best image-plane shift: a coarse grid, then a fine one about its best.
Hypothesis BestShift(const SE3& cMo, const EdgeModality& model, const OrientedChamfer& chamfer,
                     const AcquisitionParams& p) {
  const OrientedChamfer::Prepared sites = OrientedChamfer::Prepare(model.SampleVisibleEdges(cMo, p.sample_step_px));
  Vec2 best = Vec2::Zero();
  double best_score = chamfer.Score(sites);
  for (const double step : {p.shift_search_px / 2, p.shift_search_px / 8}) {
    const Vec2 centre = best;
    for (int i = -2; i <= 2; ++i) {
      for (int j = -2; j <= 2; ++j) {
        const Vec2 s = centre + step * Vec2(i, j);
        const double score = chamfer.Score(sites, s);
        if (score < best_score) best_score = score, best = s;
      }
    }
  }
  return {Shifted(cMo, model.camera(), best), best_score};
}

bool Distinct(const SE3& a, const std::vector<Hypothesis>& chosen) {
  for (const Hypothesis& h : chosen) {
    const double angle = core::LogSO3(a.rotation() * h.cMo.rotation().transpose()).norm();
    const double range = std::abs(a.translation().norm() / h.cMo.translation().norm() - 1.0);
    if (angle < kDistinctAttitudeRad && range < kDistinctRange) return false;
  }
  return true;
}

const ModelLevel& LevelAt(const ModelTrackerConfig& config, double distance_m) {
  for (const ModelLevel& l : config.levels)
    if (distance_m >= l.min_distance_m && distance_m < l.max_distance_m) return l;
  return config.levels.front();
}

// Every hypothesis scored, the best `refine_rounds refine_best` distinct ones kept, best first.
std::vector<Hypothesis> BestHypotheses(const ModelTracker& tracker, const OrientedChamfer& chamfer, const SE3& prior,
                                       const Vec3& bearing, const AcquisitionParams& p, int& scored) {
  const double range0 = prior.translation().norm();
  const ModelLevel& level = LevelAt(tracker.config(), range0);
  const EdgeModality model(level.model, level.params, tracker.camera(), nullptr);
  std::vector<Hypothesis> all;
  for (const Vec3& w : AttitudeBall(p.attitude_samples, p.attitude_uncertainty_deg * core::kDeg)) {
    for (int k = 0; k < p.range_samples; ++k) {
      const double f = p.range_samples > 1 ? -1.0 + 2.0 * k / (p.range_samples - 1) : 0.0;
      const double range = range0 * (1.0 + f * p.range_uncertainty_pct / 100.0);
      all.push_back(BestShift(SE3(core::ExpSO3(w) * prior.rotation(), range * bearing), model, chamfer, p));
    }
  }
  scored = static_cast<int>(all.size());
  auto by_score = [](const Hypothesis& a, const Hypothesis& b) { return a.score < b.score; };
  std::sort(all.begin(), all.end(), by_score);
  // The best fraction by the sites' distance is ranked again by both directions: the image's
  // edges near its sites too, so that a pose explaining fewer edges does not win.
  all.resize(std::max<std::size_t>(1, static_cast<std::size_t>(kReverseRankedFraction * all.size())));
  for (Hypothesis& h : all)
    h.score += chamfer.ReverseScore(OrientedChamfer::Prepare(model.SampleVisibleEdges(h.cMo, p.sample_step_px)));
  std::sort(all.begin(), all.end(), by_score);
  std::vector<Hypothesis> best;
  for (const Hypothesis& h : all) {
    if (static_cast<int>(best.size()) >= p.refine_rounds * p.refine_best) break;
    if (Distinct(h.cMo, best)) best.push_back(h);
  }
  return best;
}

// The band's own moving edges (their visibility state), for scoring a tracked pose.
const EdgeModality* BandEdges(const ModelTracker& tracker, int level) { return EdgesOf(tracker.modalities(level)); }

double FitScore(const ModelTracker& tracker, const OrientedChamfer& chamfer, const TrackResult& r) {
  const EdgeModality* edges = BandEdges(tracker, r.level);
  return edges != nullptr ? chamfer.Score(edges->SampleVisibleEdges(r.cMo, kFitStepPx)) : 1e300;
}

}  // namespace

std::optional<Vec2> BrightCentroid(const cv::Mat& gray) {
  cv::Mat g8, mask;
  if (gray.type() == CV_8U) {
    g8 = gray;
  } else {
    gray.convertTo(g8, CV_8U);
  }
  const double t = cv::threshold(g8, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  const cv::Moments m = cv::moments(mask, true);
  if (t < 1.0 || m.m00 < 9.0) return std::nullopt;  // a flat image: nothing stands out
  return Vec2(m.m10 / m.m00, m.m01 / m.m00);
}

AcquisitionResult Acquire(ModelTracker& tracker, const cv::Mat& image, const SE3& prior, const AcquisitionParams& p) {
  AcquisitionResult out;
  const OrientedChamfer chamfer(image, p.chamfer);
  Vec3 bearing = prior.translation().normalized();
  if (const auto centroid = BrightCentroid(image)) {
    if (const auto ray = tracker.camera().Unproject(*centroid)) bearing = ray->direction.normalized();
  }
  const std::vector<Hypothesis> best = BestHypotheses(tracker, chamfer, prior, bearing, p, out.hypotheses);
  double best_fit = 1e300;
  SE3 chosen = prior;
  for (std::size_t i = 0; i < best.size(); ++i) {
    // A further round only while nothing refined so far fits the image.
    if (i > 0 && static_cast<int>(i) % p.refine_best == 0 && best_fit <= p.acquired_max_score_px) break;
    const Hypothesis& h = best[i];
    tracker.Initialize(h.cMo, false);  // scored here, by the same fit
    const TrackResult r = tracker.Track(image);
    if (!r.target_found) continue;
    const double fit = FitScore(tracker, chamfer, r);
    if (fit < best_fit) best_fit = fit, chosen = r.cMo;
  }
  tracker.Initialize(chosen);
  out.track = tracker.Track(image);
  out.cMo = out.track.cMo;
  const EdgeModality* edges = BandEdges(tracker, out.track.level);
  if (edges == nullptr) return out;  // a band without moving edges cannot be scored: not acquired
  const std::vector<EdgeSite> sites = edges->SampleVisibleEdges(out.cMo, kFitStepPx);
  out.score_px = chamfer.Score(sites);
  out.coverage = chamfer.Coverage(sites, 2.0);
  out.acquired = out.track.target_found && out.score_px <= p.acquired_max_score_px;
  return out;
}

}  // namespace homing::tracker::edge
