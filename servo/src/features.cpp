#include "homing/servo/features.hpp"

#include <cmath>

#include "homing/core/so3.hpp"

namespace homing::servo {
namespace {

double Sinc(double x) { return std::abs(x) < 1e-8 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

core::Mat3 Skew(const core::Vec3& v) {
  core::Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace

ImagePointFeature ImagePointFeature::FromCameraPoint(const core::Vec3& p) {
  return {p.x() / p.z(), p.y() / p.z(), p.z()};
}

Eigen::Matrix<double, 2, 6> ImagePointFeature::Interaction() const {
  Eigen::Matrix<double, 2, 6> L;
  L << -1.0 / Z, 0.0, x / Z, x * y, -(1.0 + x * x), y,  //
      0.0, -1.0 / Z, y / Z, 1.0 + y * y, -x * y, -x;
  return L;
}

ThetaUFeature ThetaUFeature::FromPoses(const core::SE3& cdMc) { return {core::LogSO3(cdMc.rotation())}; }

Eigen::Matrix<double, 3, 6> ThetaUFeature::Interaction() const {
  // L_w = I + theta/2 [u]x + (1 - sinc(theta) / sinc^2(theta/2)) [u]x^2 (Malis; ViSP's cdRc case).
  Eigen::Matrix<double, 3, 6> L = Eigen::Matrix<double, 3, 6>::Zero();
  const double theta = theta_u.norm();
  core::Mat3 Lw = core::Mat3::Identity();
  if (theta > 1e-12) {
    const core::Vec3 u = theta_u / theta;
    const core::Mat3 S = Skew(u);
    const double s2 = Sinc(theta / 2.0);
    Lw += 0.5 * theta * S + (1.0 - Sinc(theta) / (s2 * s2)) * S * S;
  }
  L.rightCols<3>() = Lw;
  return L;
}

TranslationFeature TranslationFeature::FromPoses(const core::SE3& cdMc) {
  return {cdMc.translation(), cdMc.rotation()};
}

Eigen::Matrix<double, 3, 6> TranslationFeature::Interaction() const {
  Eigen::Matrix<double, 3, 6> L = Eigen::Matrix<double, 3, 6>::Zero();
  L.leftCols<3>() = cdRc;
  return L;
}

}  // namespace homing::servo
