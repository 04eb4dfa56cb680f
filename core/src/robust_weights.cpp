#include "homing/core/robust_weights.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

namespace homing::core {

std::expected<void, core::InputError> MEstimatorParams::Validate() const {
  for (auto [name, v] : {std::pair{"tukey_c", tukey_c}, {"huber_c", huber_c}, {"cauchy_c", cauchy_c}}) {
    if (!(std::isfinite(v) && v > 0))
      return std::unexpected(core::FieldError(name, fmt::format("must be positive (got {})", v)));
  }
  if (!(std::isfinite(scale_floor) && scale_floor > 0)) {
    return std::unexpected(core::FieldError("scale_floor", fmt::format("must be positive (got {})", scale_floor)));
  }
  return {};
}

double LowerMedian(Eigen::VectorXd values) {
  const auto n = values.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<Eigen::Index>(std::ceil(static_cast<double>(n) / 2.0)) - 1;
  std::nth_element(values.data(), values.data() + k, values.data() + n);
  return values[k];
}

namespace {
// The scale is computed on the finite residuals only; a NaN would poison the median.
Eigen::VectorXd FiniteOnly(const Eigen::VectorXd& r) {
  Eigen::VectorXd out(r.size());
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (std::isfinite(r[i])) out[n++] = r[i];
  }
  return out.head(n);
}
}  // namespace

double MadScale(const Eigen::VectorXd& residuals, double scale_floor) {
  const Eigen::VectorXd finite = FiniteOnly(residuals);
  if (finite.size() == 0) return scale_floor;
  const double med = LowerMedian(finite);
  const double mad = 1.4826 * LowerMedian((finite.array() - med).abs().matrix());
  return std::max(mad, scale_floor);
}

double MEstimatorWeight(MEstimator kind, double u) {
  u = std::abs(u);
  switch (kind) {
    case MEstimator::kTukey: {
      if (u > 1.0) return 0.0;
      const double a = 1.0 - u * u;
      return a * a;
    }
    case MEstimator::kHuber:
      return u > 1.0 ? 1.0 / u : 1.0;
    case MEstimator::kCauchy:
      return 1.0 / (1.0 + u * u);
  }
  return 1.0;
}

RobustWeights ComputeRobustWeights(const Eigen::VectorXd& residuals, const MEstimatorParams& params) {
  RobustWeights out;
  out.weights.resize(residuals.size());
  if (residuals.size() == 0) return out;
  const Eigen::VectorXd finite = FiniteOnly(residuals);
  const double med = finite.size() > 0 ? LowerMedian(finite) : 0.0;
  out.scale = MadScale(residuals, params.scale_floor);
  const double c = params.kind == MEstimator::kTukey   ? params.tukey_c
                   : params.kind == MEstimator::kHuber ? params.huber_c
                                                       : params.cauchy_c;
  for (Eigen::Index i = 0; i < residuals.size(); ++i) {
    const double r = residuals[i] - med;
    // A non-finite residual is an outlier by definition, never a NaN weight.
    out.weights[i] = std::isfinite(r) ? MEstimatorWeight(params.kind, r / (c * out.scale)) : 0.0;
  }
  return out;
}

}  // namespace homing::core
