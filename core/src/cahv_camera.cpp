#include "homing/core/cahv_camera.hpp"

#include <fmt/format.h>
#include <cmath>
#include <numbers>

namespace homing::core {
namespace {

constexpr double kUnitTolerance = 1e-6;

std::expected<void, InputError> CheckVector(const char* name, const Vec3& v) {
  if (!v.allFinite()) return std::unexpected(FieldError(name, "has a non-finite component"));
  return {};
}

// CAHV projection of a point already relative to C, with d(pixel)/d(point).
std::expected<Projection, ProjectionError> ProjectRelative(const CahvCamera& m, const Vec3& pc) {
  const double alpha = pc.dot(m.A);
  if (!(alpha > 0.0)) return std::unexpected(ProjectionError::kBehindCamera);
  Projection out;
  out.pixel = Vec2(pc.dot(m.H) / alpha, pc.dot(m.V) / alpha);
  out.J_pixel_point.row(0) = (m.H - out.pixel.x() * m.A).transpose() / alpha;
  out.J_pixel_point.row(1) = (m.V - out.pixel.y() * m.A).transpose() / alpha;
  return out;
}

// Unit direction of the CAHV ray through a pixel: orthogonal to H - xA and V - yA.
std::expected<Vec3, ProjectionError> CahvDirection(const CahvCamera& m, const Vec2& pixel) {
  if (!pixel.allFinite()) return std::unexpected(ProjectionError::kNotFinite);
  Vec3 d = (m.V - pixel.y() * m.A).cross(m.H - pixel.x() * m.A);
  const double n = d.norm();
  if (!(n > 0.0)) return std::unexpected(ProjectionError::kOutsideDomain);
  d /= n;
  if (d.dot(m.A) < 0.0) d = -d;
  return d;
}

// Solves k (1 + r0 + r1 k^2 + r2 k^4) = target for k >= 0 by Newton's method.
std::expected<double, ProjectionError> SolveRadial(const Vec3& R, double target) {
  double k = target / (1.0 + R.x());
  for (int iter = 0; iter < 100; ++iter) {
    const double k2 = k * k;
    const double g = k * (1.0 + R.x() + R.y() * k2 + R.z() * k2 * k2) - target;
    const double dg = 1.0 + R.x() + 3.0 * R.y() * k2 + 5.0 * R.z() * k2 * k2;
    if (!(std::abs(dg) > 1e-15)) break;
    const double step = g / dg;
    k -= step;
    if (std::abs(step) < 1e-15 * (1.0 + std::abs(k))) return k;
  }
  return std::unexpected(ProjectionError::kNoConvergence);
}

}  // namespace

std::expected<void, core::InputError> CahvCamera::Validate() const {
  if (width_px < 0 || height_px < 0) {
    return std::unexpected(
        core::FieldError("image", fmt::format("size must not be negative (got {}x{})", width_px, height_px)));
  }
  for (auto [name, v] : {std::pair{"C", C}, {"A", A}, {"H", H}, {"V", V}}) {
    if (auto ok = CheckVector(name, v); !ok) return ok;
  }
  if (std::abs(A.norm() - 1.0) > kUnitTolerance) {
    return std::unexpected(core::FieldError("A", fmt::format("must be a unit vector (|A| = {:.9g})", A.norm())));
  }
  if (!(Hs() > 0.0)) return std::unexpected(core::FieldError("H", "is parallel to A (hs = 0)"));
  if (!(Vs() > 0.0)) return std::unexpected(core::FieldError("V", "is parallel to A (vs = 0)"));
  return {};
}

std::expected<Projection, ProjectionError> CahvCamera::Project(const Vec3& p) const {
  if (!p.allFinite()) return std::unexpected(ProjectionError::kNotFinite);
  return ProjectRelative(*this, p - C);
}

std::expected<Ray, ProjectionError> CahvCamera::Unproject(const Vec2& pixel) const {
  const auto d = CahvDirection(*this, pixel);
  if (!d) return std::unexpected(d.error());
  return Ray{C, *d};
}

std::expected<void, core::InputError> CahvorCamera::Validate() const {
  if (auto ok = cahv.Validate(); !ok) return ok;
  if (auto ok = CheckVector("O", O); !ok) return ok;
  if (auto ok = CheckVector("R", R); !ok) return ok;
  if (std::abs(O.norm() - 1.0) > kUnitTolerance) {
    return std::unexpected(core::FieldError("O", fmt::format("must be a unit vector (|O| = {:.9g})", O.norm())));
  }
  if (O.dot(cahv.A) <= 0.0) return std::unexpected(core::FieldError("O", "points away from A"));
  return {};
}

// Gennery's CAHVOR: the radial distortion moves the point perpendicular to O by
// mu * lambda with mu = r0 + r1 tau + r2 tau^2, tau = |lambda|^2 / omega^2.
std::expected<Projection, ProjectionError> CahvorCamera::Project(const Vec3& p) const {
  if (!p.allFinite()) return std::unexpected(ProjectionError::kNotFinite);
  const Vec3 pc = p - cahv.C;
  const double omega = pc.dot(O);
  if (!(omega > 0.0)) return std::unexpected(ProjectionError::kBehindCamera);
  const Vec3 lambda = pc - omega * O;
  const double tau = lambda.squaredNorm() / (omega * omega);
  const double mu = R.x() + R.y() * tau + R.z() * tau * tau;
  const Vec3 pp = pc + mu * lambda;
  auto out = ProjectRelative(cahv, pp);
  if (!out) return out;
  const Mat3 P_perp = Mat3::Identity() - O * O.transpose();
  const Eigen::RowVector3d dtau =
      2.0 * lambda.transpose() / (omega * omega) - 2.0 * lambda.squaredNorm() / (omega * omega * omega) * O.transpose();
  const Eigen::RowVector3d dmu = (R.y() + 2.0 * R.z() * tau) * dtau;
  const Mat3 dpp = Mat3::Identity() + mu * P_perp + lambda * dmu;
  out->J_pixel_point = out->J_pixel_point * dpp;
  return out;
}

std::expected<Ray, ProjectionError> CahvorCamera::Unproject(const Vec2& pixel) const {
  const auto w = CahvDirection(cahv, pixel);
  if (!w) return std::unexpected(w.error());
  const double omega = w->dot(O);
  if (!(omega > 0.0)) return std::unexpected(ProjectionError::kOutsideDomain);
  // Distorted point at unit distance along O; distortion only scales the perpendicular
  // part, |lambda_d| = k (1 + mu(k^2)) with k the undistorted |lambda|.
  const Vec3 lambda_d = *w / omega - O;
  const double l_d = lambda_d.norm();
  Vec3 dir = O;
  if (l_d > 1e-15) {
    const auto k = SolveRadial(R, l_d);
    if (!k) return std::unexpected(k.error());
    dir = O + lambda_d * (*k / l_d);
  } else {
    dir = O + lambda_d / (1.0 + R.x());
  }
  return Ray{cahv.C, dir.normalized()};
}

std::expected<double, std::string> CahvoreLinearity(int model_type, double parameter) {
  switch (model_type) {
    case 1:
      return 1.0;
    case 2:
      return 0.0;
    case 3:
      if (!std::isfinite(parameter)) return std::unexpected(std::string("linearity parameter P is not finite"));
      return parameter;
    default:
      return std::unexpected(fmt::format("CAHVORE model type T must be 1, 2 or 3 (got {})", model_type));
  }
}

std::expected<void, core::InputError> CahvoreCamera::Validate() const {
  if (auto ok = cahvor.Validate(); !ok) return ok;
  if (auto ok = CheckVector("E", E); !ok) return ok;
  if (!std::isfinite(linearity)) return std::unexpected(core::FieldError("linearity", "is not finite"));
  return {};
}

namespace {

// chi(theta) for Gennery's linearity L, and d chi / d theta.
std::pair<double, double> Chi(double theta, double L) {
  if (L < -1e-15) return {std::sin(L * theta) / L, std::cos(L * theta)};
  if (L > 1e-15) {
    const double c = std::cos(L * theta);
    return {std::tan(L * theta) / L, 1.0 / (c * c)};
  }
  return {theta, 1.0};
}

double PupilShift(const Vec3& E, double theta) {  // E(theta) = e0 + e1 theta^2 + e2 theta^4
  const double t2 = theta * theta;
  return E.x() + E.y() * t2 + E.z() * t2 * t2;
}

}  // namespace

// Gennery (2006) general CAHVORE: the incoming ray at angle theta from O crosses the
// axis at C + Delta O, Delta = E(theta) (theta / sin(theta) - 1); theta solves
// F = zeta sin(theta) - l cos(theta) - (theta - sin(theta)) E(theta) = 0.
std::expected<Projection, ProjectionError> CahvoreCamera::Project(const Vec3& p) const {
  if (!p.allFinite()) return std::unexpected(ProjectionError::kNotFinite);
  const Vec3& O = cahvor.O;
  const Vec3& R = cahvor.R;
  const Vec3 pc = p - cahvor.cahv.C;
  const double zeta = pc.dot(O);
  const Vec3 ll = pc - zeta * O;
  const double l = ll.norm();
  double theta = std::atan2(l, zeta);
  double upsilon = 1.0;
  bool converged = false;
  for (int iter = 0; iter < 100; ++iter) {
    const double s = std::sin(theta), c = std::cos(theta);
    const double t2 = theta * theta;
    const double Et = PupilShift(E, theta);
    const double dEt = 2.0 * E.y() * theta + 4.0 * E.z() * t2 * theta;
    upsilon = zeta * c + l * s - (1.0 - c) * Et - (theta - s) * dEt;
    const double F = zeta * s - l * c - (theta - s) * Et;
    const double dtheta = F / upsilon;
    theta -= dtheta;
    if (!std::isfinite(theta)) break;
    if (std::abs(dtheta) < 1e-12) {
      converged = true;
      break;
    }
  }
  if (!converged) return std::unexpected(ProjectionError::kNoConvergence);
  if (theta * std::abs(linearity) > std::numbers::pi / 2.0 || theta < 0.0) {
    return std::unexpected(ProjectionError::kOutsideDomain);
  }
  const Mat3 P_perp = Mat3::Identity() - O * O.transpose();
  Vec3 pd = pc;
  Mat3 dpd = Mat3::Identity() + R.x() * P_perp;
  if (theta > 1e-8 && l > 0.0) {
    const auto [chi, dchi_dtheta] = Chi(theta, linearity);
    const double chi2 = chi * chi;
    const double zeta_p = l / chi;
    const double mu = R.x() + R.y() * chi2 + R.z() * chi2 * chi2;
    pd = zeta_p * O + (1.0 + mu) * ll;
    // Implicit derivative of theta: dtheta/dp = -(F_zeta dzeta/dp + F_l dl/dp) / F_theta.
    const Eigen::RowVector3d dl = ll.transpose() / l;
    const Eigen::RowVector3d dtheta = -(std::sin(theta) * O.transpose() - std::cos(theta) * dl) / upsilon;
    const Eigen::RowVector3d dchi = dchi_dtheta * dtheta;
    const Eigen::RowVector3d dzeta_p = (dl * chi - l * dchi) / chi2;
    const Eigen::RowVector3d dmu = (2.0 * R.y() * chi + 4.0 * R.z() * chi2 * chi) * dchi;
    dpd = O * dzeta_p + (1.0 + mu) * P_perp + ll * dmu;
  }
  auto out = ProjectRelative(cahvor.cahv, pd);
  if (!out) return out;
  out->J_pixel_point = out->J_pixel_point * dpd;
  return out;
}

std::expected<Ray, ProjectionError> CahvoreCamera::Unproject(const Vec2& pixel) const {
  const Vec3& O = cahvor.O;
  const auto w = CahvDirection(cahvor.cahv, pixel);
  if (!w) return std::unexpected(w.error());
  const double omega = w->dot(O);
  if (!(omega > 0.0)) return std::unexpected(ProjectionError::kOutsideDomain);
  const Vec3 lambda_d = *w / omega - O;
  const double q = lambda_d.norm();  // = chi (1 + mu(chi))
  if (q < 1e-15) return Ray{cahvor.cahv.C, O};
  const auto chi = SolveRadial(cahvor.R, q);
  if (!chi) return std::unexpected(chi.error());
  double theta = *chi;
  const double L = linearity;
  if (L > 1e-15) {
    theta = std::atan(L * *chi) / L;
  } else if (L < -1e-15) {
    if (std::abs(L * *chi) > 1.0) return std::unexpected(ProjectionError::kOutsideDomain);
    theta = std::asin(L * *chi) / L;
  }
  const Vec3 u = lambda_d / q;
  const double s = std::sin(theta);
  const double delta = s > 1e-12 ? PupilShift(E, theta) * (theta / s - 1.0) : 0.0;
  return Ray{cahvor.cahv.C + delta * O, (std::cos(theta) * O + s * u).normalized()};
}

}  // namespace homing::core
