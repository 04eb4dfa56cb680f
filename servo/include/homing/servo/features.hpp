#pragma once
// Visual features as small value types that own their interaction matrices (ViSP's
// vpFeaturePoint, vpFeatureThetaU, vpFeatureTranslation): each gives its value s and
// L_s with ds/dt = L_s v for the camera twist v = (v, w) in the camera frame.
#include <Eigen/Core>

#include "homing/core/se3.hpp"
#include "homing/core/types.hpp"

namespace homing::servo {

using Interaction = Eigen::Matrix<double, Eigen::Dynamic, 6>;

// A point's normalised image coordinates (x, y) = (X/Z, Y/Z) and its depth Z.
struct ImagePointFeature {
  double x = 0.0, y = 0.0, Z = 1.0;

  static ImagePointFeature FromCameraPoint(const core::Vec3& p_c);
  core::Vec2 value() const { return {x, y}; }
  Eigen::Matrix<double, 2, 6> Interaction() const;
};

// theta-u of the rotation cdRc (current camera frame in the desired one), regulated to 0.
struct ThetaUFeature {
  core::Vec3 theta_u = core::Vec3::Zero();

  static ThetaUFeature FromPoses(const core::SE3& cdMc);
  Eigen::Matrix<double, 3, 6> Interaction() const;
};

// The translation cdtc of the current camera frame in the desired one, regulated to 0.
struct TranslationFeature {
  core::Vec3 t = core::Vec3::Zero();
  core::Mat3 cdRc = core::Mat3::Identity();

  static TranslationFeature FromPoses(const core::SE3& cdMc);
  Eigen::Matrix<double, 3, 6> Interaction() const;
};

}  // namespace homing::servo
