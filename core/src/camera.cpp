#include "homing/core/camera.hpp"

#include <cmath>

namespace homing::core {
namespace {

const CahvCamera& CahvOf(const CahvCamera& c) { return c; }
const CahvCamera& CahvOf(const CahvorCamera& c) { return c.cahv; }
const CahvCamera& CahvOf(const CahvoreCamera& c) { return c.cahvor.cahv; }
CahvCamera& CahvOf(CahvCamera& c) { return c; }
CahvCamera& CahvOf(CahvorCamera& c) { return c.cahv; }
CahvCamera& CahvOf(CahvoreCamera& c) { return c.cahvor.cahv; }

// Every CAHV-family model projects with Project(p) and gives a pixel.
template <typename M>
std::expected<Vec2, ProjectionError> PixelOf(const M& m, const Vec3& p_c) {
  auto p = m.Project(p_c);
  if (!p) return std::unexpected(p.error());
  return p->pixel;
}

// The CAHV core's centre, axes and focal length; the pinhole has its own (above).
Vec3 CahvCenter(const PinholeCamera&) { return Vec3::Zero(); }
template <typename M>
Vec3 CahvCenter(const M& m) {
  return CahvOf(m).C;
}
Mat3 CahvAxes(const PinholeCamera&) { return Mat3::Identity(); }
template <typename M>
Mat3 CahvAxes(const M& m) {
  const CahvCamera& c = CahvOf(m);
  Mat3 R;
  R.row(0) = c.HorizontalAxis().transpose();
  R.row(1) = c.VerticalAxis().transpose();
  R.row(2) = c.A.normalized().transpose();
  return R;
}
double CahvFocalPx(const PinholeCamera& p) { return 0.5 * (p.fx + p.fy); }
template <typename M>
double CahvFocalPx(const M& m) {
  return 0.5 * (CahvOf(m).Hs() + CahvOf(m).Vs());
}

}  // namespace

// The image size of any model: the pinhole's own, or its CAHV core's.
std::pair<int, int> Camera::SizePx() const {
  return std::visit(
      [](const auto& m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, PinholeCamera>)
          return std::pair{m.width_px, m.height_px};
        else
          return std::pair{CahvOf(m).width_px, CahvOf(m).height_px};
      },
      model_);
}

std::expected<void, core::InputError> Camera::Validate() const {
  return std::visit([](const auto& m) { return m.Validate(); }, model_);
}

std::string_view Camera::Name() const {
  static constexpr std::string_view kNames[] = {"pinhole", "CAHV", "CAHVOR", "CAHVORE"};
  return kNames[model_.index()];
}

std::expected<Projection, ProjectionError> Camera::Project(const Vec3& p_c) const {
  return std::visit([&](const auto& m) { return m.Project(p_c); }, model_);
}

std::expected<Vec2, ProjectionError> Camera::ProjectPoint(const Vec3& p_c) const {
  if (const auto* pinhole = std::get_if<PinholeCamera>(&model_)) return pinhole->ProjectPoint(p_c);
  return std::visit([&](const auto& m) { return PixelOf(m, p_c); }, model_);
}

std::expected<Ray, ProjectionError> Camera::Unproject(const Vec2& pixel) const {
  return std::visit([&](const auto& m) { return m.Unproject(pixel); }, model_);
}

Vec3 Camera::Center() const {
  if (std::holds_alternative<PinholeCamera>(model_)) return Vec3::Zero();
  return std::visit([](const auto& m) { return CahvCenter(m); }, model_);
}

Mat3 Camera::Axes() const {
  if (std::holds_alternative<PinholeCamera>(model_)) return Mat3::Identity();
  return std::visit([](const auto& m) { return CahvAxes(m); }, model_);
}

double Camera::FocalPx() const {
  if (const auto* p = std::get_if<PinholeCamera>(&model_)) return 0.5 * (p->fx + p->fy);
  return std::visit([](const auto& m) { return CahvFocalPx(m); }, model_);
}

bool Camera::InImage(const Vec2& pixel, double margin_px) const {
  return pixel.x() >= -0.5 + margin_px && pixel.y() >= -0.5 + margin_px && pixel.x() <= width_px() - 0.5 - margin_px &&
         pixel.y() <= height_px() - 0.5 - margin_px;
}

Camera Camera::ScaledImage(double factor) const {
  Camera out = *this;
  std::visit(
      [&](auto& m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, PinholeCamera>) {
          m.fx *= factor, m.fy *= factor, m.cx *= factor, m.cy *= factor;
          m.width_px = static_cast<int>(std::ceil(m.width_px * factor));
          m.height_px = static_cast<int>(std::ceil(m.height_px * factor));
        } else {
          // x = (P - C).H / (P - C).A: scaling the image scales H and V; the radial terms
          // act on the ray before projection and are unchanged.
          CahvCamera& c = CahvOf(m);
          c.H *= factor, c.V *= factor;
          c.width_px = static_cast<int>(std::ceil(c.width_px * factor));
          c.height_px = static_cast<int>(std::ceil(c.height_px * factor));
        }
      },
      out.model_);
  return out;
}

}  // namespace homing::core
