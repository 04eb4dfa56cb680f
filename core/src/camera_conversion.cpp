#include "homing/core/camera_conversion.hpp"

#include <fmt/format.h>
#include <cmath>

namespace homing::core {

std::expected<CahvCamera, std::string> PinholeToCahv(const PinholeCamera& camera, const SE3& wMc) {
  if (auto ok = camera.Validate(); !ok) return std::unexpected(ok.error().ToString());
  if (!camera.distortion.IsZero()) {
    return std::unexpected(std::string("pinhole camera has distortion; CAHV cannot hold it (use CAHVOR)"));
  }
  const Mat3& R = wMc.rotation();
  CahvCamera out;
  out.width_px = camera.width_px;
  out.height_px = camera.height_px;
  out.C = wMc.translation();
  out.A = R.col(2);
  out.H = camera.fx * R.col(0) + camera.cx * out.A;
  out.V = camera.fy * R.col(1) + camera.cy * out.A;
  return out;
}

std::expected<CahvorCamera, std::string> PinholeToCahvor(const PinholeCamera& camera, const SE3& wMc) {
  const Distortion& d = camera.distortion;
  if (d.p1 != 0 || d.p2 != 0 || d.k3 != 0 || d.k4 != 0 || d.k5 != 0 || d.k6 != 0) {
    return std::unexpected(std::string("only radial k1, k2 distortion converts exactly to CAHVOR"));
  }
  PinholeCamera ideal = camera;
  ideal.distortion = Distortion{};
  auto cahv = PinholeToCahv(ideal, wMc);
  if (!cahv) return std::unexpected(cahv.error());
  // With O = A, tau = x^2 + y^2 and the perpendicular part scales by 1 + r1 r^2 + r2 r^4,
  // which is OpenCV's radial factor with k1 = r1, k2 = r2.
  return CahvorCamera{*cahv, cahv->A, Vec3(0.0, d.k1, d.k2)};
}

std::expected<PinholeFromCahv, std::string> CahvToPinhole(const CahvCamera& cahv, double max_skew_rad) {
  if (auto ok = cahv.Validate(); !ok) return std::unexpected(ok.error().ToString());
  const Vec3 h = cahv.HorizontalAxis();
  const Vec3 v = cahv.VerticalAxis();
  const double skew = std::asin(std::clamp(h.dot(v), -1.0, 1.0));
  if (std::abs(skew) > max_skew_rad) {
    return std::unexpected(
        fmt::format("H' and V' are not orthogonal (skew {:.3g} rad > {:.3g} rad)", skew, max_skew_rad));
  }
  Mat3 R;
  R.col(0) = h;
  R.col(1) = v;
  R.col(2) = cahv.A.normalized();
  if (R.determinant() < 0.0) return std::unexpected(std::string("H', V', A form a left-handed frame"));
  PinholeFromCahv out;
  out.camera.width_px = cahv.width_px;
  out.camera.height_px = cahv.height_px;
  out.camera.fx = cahv.Hs();
  out.camera.fy = cahv.Vs();
  out.camera.cx = cahv.Hc();
  out.camera.cy = cahv.Vc();
  out.wMc = SE3(NearestRotation(R), cahv.C);
  out.skew_rad = skew;
  return out;
}

std::expected<PinholeFromCahv, std::string> CahvorToPinhole(const CahvorCamera& cahvor, double max_skew_rad) {
  const double axis_angle = std::acos(std::clamp(cahvor.O.normalized().dot(cahvor.cahv.A.normalized()), -1.0, 1.0));
  if (axis_angle > max_skew_rad) {
    return std::unexpected(fmt::format("O is not parallel to A ({:.3g} rad); not a pinhole distortion", axis_angle));
  }
  auto out = CahvToPinhole(cahvor.cahv, max_skew_rad);
  if (!out) return out;
  // Perpendicular scale (1 + r0 + r1 r^2 + r2 r^4) = (1 + r0)(1 + k1 r^2 + k2 r^4).
  const double s = 1.0 + cahvor.R.x();
  out->camera.fx *= s;
  out->camera.fy *= s;
  out->camera.distortion.k1 = cahvor.R.y() / s;
  out->camera.distortion.k2 = cahvor.R.z() / s;
  return out;
}

}  // namespace homing::core
