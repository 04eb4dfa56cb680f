#include "homing/core/pinhole_camera.hpp"

#include <fmt/format.h>
#include <cmath>

namespace homing::core {

bool Distortion::IsZero() const {
  for (double c : ToArray()) {
    if (c != 0.0) return false;
  }
  return true;
}

std::expected<void, core::InputError> PinholeCamera::Validate() const {
  if (width_px <= 0)
    return std::unexpected(core::FieldError("width_px", fmt::format("must be positive (got {})", width_px)));
  if (height_px <= 0)
    return std::unexpected(core::FieldError("height_px", fmt::format("must be positive (got {})", height_px)));
  if (!(std::isfinite(fx) && fx > 0))
    return std::unexpected(core::FieldError("fx", fmt::format("must be positive and finite (got {})", fx)));
  if (!(std::isfinite(fy) && fy > 0))
    return std::unexpected(core::FieldError("fy", fmt::format("must be positive and finite (got {})", fy)));
  if (!std::isfinite(cx)) return std::unexpected(core::FieldError("cx", fmt::format("must be finite (got {})", cx)));
  if (!std::isfinite(cy)) return std::unexpected(core::FieldError("cy", fmt::format("must be finite (got {})", cy)));
  const char* names[] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
  const auto d = distortion.ToArray();
  for (int i = 0; i < 8; ++i) {
    if (!std::isfinite(d[i]))
      return std::unexpected(core::FieldError("distortion", fmt::format("{} must be finite (got {})", names[i], d[i])));
  }
  return {};
}

Vec2 PinholeCamera::Distort(const Vec2& xy, Mat2* J_out_xy) const {
  const Distortion& d = distortion;
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double num = 1.0 + d.k1 * r2 + d.k2 * r4 + d.k3 * r6;
  const double den = 1.0 + d.k4 * r2 + d.k5 * r4 + d.k6 * r6;
  const double rad = num / den;
  const Vec2 out(x * rad + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
                 y * rad + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y);
  if (J_out_xy != nullptr) {
    const double dnum = d.k1 + 2.0 * d.k2 * r2 + 3.0 * d.k3 * r4;
    const double dden = d.k4 + 2.0 * d.k5 * r2 + 3.0 * d.k6 * r4;
    const double drad = (dnum * den - num * dden) / (den * den);  // d rad / d r2
    const double cross = 2.0 * x * y * drad + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    *J_out_xy << rad + 2.0 * x * x * drad + 2.0 * d.p1 * y + 6.0 * d.p2 * x, cross, cross,
        rad + 2.0 * y * y * drad + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
  }
  return out;
}

std::expected<Vec2, ProjectionError> PinholeCamera::Undistort(const Vec2& xy_distorted) const {
  if (!xy_distorted.allFinite()) return std::unexpected(ProjectionError::kNotFinite);
  if (distortion.IsZero()) return xy_distorted;
  Vec2 xy = xy_distorted;
  for (int iter = 0; iter < 50; ++iter) {
    Mat2 J;
    const Vec2 f = Distort(xy, &J) - xy_distorted;
    if (f.norm() < 1e-15) return xy;
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) break;
    xy -= J.inverse() * f;
    if (!xy.allFinite()) break;
  }
  if ((Distort(xy) - xy_distorted).norm() < 1e-12) return xy;
  return std::unexpected(ProjectionError::kNoConvergence);
}

std::expected<Projection, ProjectionError> PinholeCamera::Project(const Vec3& p_C) const {
  if (!p_C.allFinite()) return std::unexpected(ProjectionError::kNotFinite);
  if (p_C.z() <= 0.0) return std::unexpected(ProjectionError::kBehindCamera);
  const double inv_z = 1.0 / p_C.z();
  const Vec2 xy(p_C.x() * inv_z, p_C.y() * inv_z);
  Mat2 Jd;
  const Vec2 xyd = Distort(xy, &Jd);
  Mat23 J_xy_p;
  J_xy_p << inv_z, 0.0, -xy.x() * inv_z, 0.0, inv_z, -xy.y() * inv_z;
  Projection out;
  out.pixel = Vec2(fx * xyd.x() + cx, fy * xyd.y() + cy);
  out.J_pixel_point = Eigen::DiagonalMatrix<double, 2>(fx, fy) * Jd * J_xy_p;
  return out;
}

std::expected<Vec2, ProjectionError> PinholeCamera::ProjectPoint(const Vec3& p_C) const {
  if (!p_C.allFinite()) return std::unexpected(ProjectionError::kNotFinite);
  if (p_C.z() <= 0.0) return std::unexpected(ProjectionError::kBehindCamera);
  const Vec2 xyd = Distort(Vec2(p_C.x() / p_C.z(), p_C.y() / p_C.z()));
  return Vec2(fx * xyd.x() + cx, fy * xyd.y() + cy);
}

std::expected<Ray, ProjectionError> PinholeCamera::Unproject(const Vec2& pixel) const {
  if (!pixel.allFinite()) return std::unexpected(ProjectionError::kNotFinite);
  const auto xy = Undistort(Vec2((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
  if (!xy) return std::unexpected(xy.error());
  return Ray{Vec3::Zero(), Vec3(xy->x(), xy->y(), 1.0).normalized()};
}

bool PinholeCamera::InImage(const Vec2& pixel, double margin_px) const {
  return pixel.x() >= -0.5 + margin_px && pixel.y() >= -0.5 + margin_px && pixel.x() <= width_px - 0.5 - margin_px &&
         pixel.y() <= height_px - 0.5 - margin_px;
}

}  // namespace homing::core
