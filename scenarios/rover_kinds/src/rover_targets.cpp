// Seed 001 Fig. 7 and 9: the targets the scientist picks in the first image (PickTargets).
#include <algorithm>
#include <cmath>

#include "homing/core/types.hpp"
#include "homing/scenarios/rover_data_set.hpp"

namespace homing::scenarios {

using core::Vec2;
using core::Vec3;

namespace {

// p_s seen, unoccluded and inside the image, from the camera (a crab arc turns faces away).
bool VisibleFrom(const sim::RoverWorld& world, const core::CahvorCamera& cam, const Vec3& p_s, int margin_px) {
  const auto px = cam.Project(p_s);
  if (!px || px->pixel.x() < margin_px || px->pixel.y() < margin_px ||
      px->pixel.x() > cam.cahv.width_px - 1 - margin_px || px->pixel.y() > cam.cahv.height_px - 1 - margin_px) {
    return false;
  }
  const Vec3 dir = (p_s - cam.cahv.C).normalized();
  const auto hit = world.Intersect(cam.cahv.C, dir);
  return hit && (hit->p_s - p_s).norm() < 5e-3;
}

// The operating guideline (seed 001 5.2) at the traverse's end too: p_s visible from the
// last stop's camera with its whole template on the rock there (a face that turns to a
// ledge or a silhouette as the view steepens is no place for a target).
bool OnFaceAtTheEnd(const sim::RoverWorld& world, const core::CahvorCamera& last, int rock, const Vec3& p_s,
                    double half_px) {
  if (!VisibleFrom(world, last, p_s, static_cast<int>(half_px) + 2)) return false;
  const auto px = last.Project(p_s);
  for (const Vec2& d :
       {Vec2(half_px, half_px), Vec2(-half_px, half_px), Vec2(half_px, -half_px), Vec2(-half_px, -half_px)})
    if (!OnRock(world, last, rock, px->pixel + d)) return false;
  return true;
}

// The boundary target: straight above the rock's image centre, the first row whose
// template's upper half leaves the rock (the template straddles the silhouette).
std::optional<PickedTarget> BoundaryTarget(const sim::RoverWorld& world, const core::CahvorCamera& cam, int rock,
                                           const Vec2& centre_px, double radius_px, double half_px) {
  for (double dv = 0.0; dv < 1.5 * radius_px; dv += 1.0) {
    const Vec2 px = centre_px - Vec2(0.0, dv);
    const auto p = OnRock(world, cam, rock, px);
    if (!p) return std::nullopt;  // left the rock before the template reached its edge
    if (!OnRock(world, cam, rock, px - Vec2(0.0, half_px)))
      return PickedTarget{.designated_px = px, .p_s = *p, .designated_s = *p, .boundary = true};
  }
  return std::nullopt;
}

}  // namespace

std::vector<PickedTarget> PickTargets(const RoverConfig& c, const sim::RoverWorld& world, const DataSet& data,
                                      int template_px) {
  const DataStop& first = data.stops.front();
  const core::CahvorCamera& cam = first.left_true;
  const auto centre = cam.Project(world.RockCentre(c.target_rock));
  if (!centre) return {};
  const double radius_px = c.navcam.FocalPx() * c.world.rocks[c.target_rock].rock.radii_m.y() / first.distance_m;
  const double h = 0.5 * template_px + 2.0;
  const DataStop& last = data.stops.back();  // the template keeps its pixel size: h there too
  std::vector<PickedTarget> out;
  for (int line = 0; line < 2; ++line) {
    const int wanted = line == 0 ? (c.targets + 1) / 2 : c.targets / 2;
    const double v = centre->pixel.y() + (line == 0 ? -0.12 : 0.18) * radius_px;
    std::vector<PickedTarget> valid;  // a fine sweep across the face, then evenly spaced picks
    for (int i = 0; i <= 200; ++i) {
      const Vec2 px(centre->pixel.x() + radius_px * (-0.9 + 1.8 * i / 200.0), v);
      auto p = OnRock(world, cam, c.target_rock, px);
      for (const Vec2& d : {Vec2(h, h), Vec2(-h, h), Vec2(h, -h), Vec2(-h, -h)})
        p = p && OnRock(world, cam, c.target_rock, px + d) ? p : std::nullopt;
      if (p && !OnFaceAtTheEnd(world, last.left_true, c.target_rock, *p, h)) p = std::nullopt;
      if (p) valid.push_back({.designated_px = px, .p_s = *p, .designated_s = *p, .boundary = false});
    }
    for (int j = 0; j < wanted && !valid.empty(); ++j) {  // the central 70 % of the face, evenly
      const double f = wanted == 1 ? 0.5 : 0.15 + 0.7 * j / (wanted - 1);
      out.push_back(valid[static_cast<std::size_t>(std::lround(f * (valid.size() - 1)))]);
    }
  }
  for (int b = 0; b < c.boundary_targets; ++b) {
    const Vec2 shifted = centre->pixel + Vec2((b - 0.5 * (c.boundary_targets - 1)) * 2.0 * h, 0.0);
    if (auto t = BoundaryTarget(world, cam, c.target_rock, shifted, radius_px, 0.5 * template_px)) out.push_back(*t);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    PickedTarget& t = out[i];
    t.designated_s = t.p_s;
    if (c.designation != RoverConfig::Designation::kSitePoint) continue;
    // The given point is off by the map's error; what the tracker then follows is the
    // surface point where it projects (the scored truth).
    std::mt19937_64 rng(c.seed * 7919 + i);
    std::normal_distribution<double> n(0.0, c.designation_sigma_m);
    t.designated_s = t.p_s + Vec3(n(rng), n(rng), n(rng));
    const auto px = cam.Project(t.designated_s);
    const auto hit = px ? OnRock(world, cam, c.target_rock, px->pixel) : std::nullopt;
    if (hit) t.designated_px = px->pixel, t.p_s = *hit;
  }
  return out;
}

}  // namespace homing::scenarios
