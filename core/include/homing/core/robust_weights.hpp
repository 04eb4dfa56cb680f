#pragma once
// M-estimator weights with a MAD scale, as in ViSP's vpRobust (its oracle in tests):
// residuals are centred on their median, the scale is 1.4826 * median(|r - med|)
// floored at scale_floor, and each weight is w(|r - med| / (c * scale)).
#include <expected>

#include <string>
#include "homing/core/input_error.hpp"

#include <Eigen/Core>

namespace homing::core {

enum class MEstimator { kTukey, kHuber, kCauchy };

struct MEstimatorParams {
  MEstimator kind = MEstimator::kTukey;
  // Tuning constants in units of the scale. Tukey 4.6851 and Cauchy 2.3849 give 95 %
  // efficiency at the normal; Huber's textbook 1.345 does too (ViSP uses 1.2107).
  double tukey_c = 4.6851;
  double huber_c = 1.345;
  double cauchy_c = 2.3849;
  // Lowest scale the MAD may report, in residual units (ViSP's default for
  // normalised image coordinates: 0.0017).
  double scale_floor = 0.0017;

  std::expected<void, core::InputError> Validate() const;
};

// Median as ViSP computes it: element ceil(n/2) - 1 of the sorted values (the lower
// median for even n). NaN for an empty input.
double LowerMedian(Eigen::VectorXd values);

// 1.4826 * median(|r - median(r)|), floored at scale_floor.
double MadScale(const Eigen::VectorXd& residuals, double scale_floor);

// The weight function of one M-estimator at a normalised residual u = |r| / (c * scale).
double MEstimatorWeight(MEstimator kind, double u);

struct RobustWeights {
  Eigen::VectorXd weights;  // in [0, 1]
  double scale = 0.0;       // the MAD scale used
};
RobustWeights ComputeRobustWeights(const Eigen::VectorXd& residuals, const MEstimatorParams& params);

}  // namespace homing::core
