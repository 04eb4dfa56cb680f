#pragma once
// The camera's sensor: optics blur, exposure and gain, photon (Poisson) and read
// (Gaussian) noise, full-well saturation and quantisation. Deterministic: each pixel's
// noise comes from a counter-based generator keyed by (seed, frame_index, row), so the
// same inputs give the same image on any number of threads. Gaussian draws come from a
// table of 65536 normal quantiles (variance 0.9998, tails to 4.3 sigma): a lookup per
// sample instead of a logarithm, which made the noise the costliest part of a frame.
#include <cstdint>
#include <expected>

#include <string>
#include "homing/core/input_error.hpp"

#include <opencv2/core.hpp>

namespace homing::sim {

enum class PixelFormat { kU8, kU16, kF32 };

struct SensorModel {
  double electrons_per_radiance = 20000.0;  // exposure: photo-electrons for radiance 1
  double gain_dn_per_electron = 0.02;       // DN per electron (8 bit: 255 DN at 12750 e-)
  double full_well_electrons = 20000.0;
  double read_noise_electrons = 8.0;  // 1 sigma
  double black_level_dn = 0.0;        // offset added before clamping at 0 (keeps dark noise unclipped)
  bool shot_noise = true;
  double defocus_sigma_px = 0.0;  // Gaussian blur of the optics
  double motion_blur_px = 0.0;    // length of a linear motion blur
  double motion_blur_angle_rad = 0.0;
  PixelFormat format = PixelFormat::kU8;
  std::uint64_t seed = 1;
  std::uint64_t frame_index = 0;

  std::expected<void, core::InputError> Validate() const;
};

// radiance: CV_32F. Returns CV_8U, CV_16U or CV_32F (DN, unquantised) per `format`.
cv::Mat ApplySensor(const cv::Mat& radiance, const SensorModel& sensor);
// The same into `out`, reusing its buffer when it has the right size and type.
void ApplySensor(const cv::Mat& radiance, const SensorModel& sensor, cv::Mat& out);

}  // namespace homing::sim
