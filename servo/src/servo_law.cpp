#include "homing/servo/servo_law.hpp"

#include <cmath>
#include "homing/core/svd.hpp"

namespace homing::servo {

double Gain::At(double e) const {
  if (lambda_0 == lambda_inf) return lambda_0;
  const double d = lambda_0 - lambda_inf;
  return d * std::exp(-slope_0 * e / d) + lambda_inf;
}

ServoOutput ServoLaw(const Interaction& L, const Eigen::VectorXd& error, const Gain& gain) {
  ServoOutput out;
  out.L = L;
  out.error = error;
  out.lambda = gain.At(error.size() > 0 ? error.cwiseAbs().maxCoeff() : 0.0);
  const core::SvdX svd(L, Eigen::ComputeThinU | Eigen::ComputeThinV);
  out.v = -out.lambda * svd.solve(error);
  return out;
}

ServoOutput TwoHalfDServo(const core::SE3& cMo, const core::SE3& cdMo, const core::Vec3& target_o, const Gain& gain) {
  const core::SE3 cdMc = cdMo * cMo.Inverse();
  const ImagePointFeature p = ImagePointFeature::FromCameraPoint(cMo * target_o);
  const ImagePointFeature pd = ImagePointFeature::FromCameraPoint(cdMo * target_o);
  const ThetaUFeature tu = ThetaUFeature::FromPoses(cdMc);
  const TranslationFeature t = TranslationFeature::FromPoses(cdMc);
  Interaction L(6, 6);
  L.topRows<2>() = p.Interaction();
  L.row(2) = tu.Interaction().row(2);
  L.bottomRows<3>() = t.Interaction();
  Eigen::VectorXd e(6);
  e << p.x - pd.x, p.y - pd.y, tu.theta_u.z(), t.t;
  return ServoLaw(L, e, gain);
}

ServoOutput PositionBasedServo(const core::SE3& cMo, const core::SE3& cdMo, const Gain& gain) {
  const core::SE3 cdMc = cdMo * cMo.Inverse();
  const TranslationFeature t = TranslationFeature::FromPoses(cdMc);
  const ThetaUFeature tu = ThetaUFeature::FromPoses(cdMc);
  Interaction L(6, 6);
  L.topRows<3>() = t.Interaction();
  L.bottomRows<3>() = tu.Interaction();
  Eigen::VectorXd e(6);
  e << t.t, tu.theta_u;
  return ServoLaw(L, e, gain);
}

ServoOutput ImageBasedServo(const core::SE3& cMo, const core::SE3& cdMo, const std::vector<core::Vec3>& points_o,
                            const Gain& gain) {
  const int n = static_cast<int>(points_o.size());
  Interaction L(2 * n, 6);
  Eigen::VectorXd e(2 * n);
  for (int i = 0; i < n; ++i) {
    const ImagePointFeature p = ImagePointFeature::FromCameraPoint(cMo * points_o[i]);
    const ImagePointFeature pd = ImagePointFeature::FromCameraPoint(cdMo * points_o[i]);
    L.middleRows<2>(2 * i) = p.Interaction();
    e.segment<2>(2 * i) = p.value() - pd.value();
  }
  return ServoLaw(L, e, gain);
}

}  // namespace homing::servo
