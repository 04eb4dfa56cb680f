#include "homing/sim/sensor.hpp"

#include <fmt/format.h>

#include <tbb/parallel_for.h>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace homing::sim {
namespace {

// splitmix64: a counter-based generator, so noise does not depend on thread order.
inline std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
inline double Uniform(std::uint64_t& state) {  // in (0, 1)
  state = Mix(state);
  return ((state >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
// 65536 quantiles of the standard normal, (i + 1/2) / 65536: a table lookup per sample,
// far cheaper than a logarithm per sample. Its variance is 0.9998, the tails stop at 4.3
// sigma; plenty for sensor noise.
const std::array<float, 65536>& NormalQuantiles() {
  static const std::array<float, 65536> table = [] {
    std::array<float, 65536> t{};
    for (int i = 0; i < 65536; ++i) {
      const double p = (i + 0.5) / 65536.0;
      double x = 0.0;  // Newton on Phi(x) = p, Phi(x) = erfc(-x / sqrt 2) / 2
      for (int it = 0; it < 60; ++it) {
        const double f = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
        const double d = std::exp(-0.5 * x * x) / std::sqrt(2.0 * 3.141592653589793);
        const double step = f / d;
        x -= std::clamp(step, -1.0, 1.0);
        if (std::abs(step) < 1e-12) break;
      }
      t[i] = static_cast<float>(x);
    }
    return t;
  }();
  return table;
}

inline double Poisson(double lambda, std::uint64_t& state) {  // Knuth, exact for small means
  if (lambda <= 0.0) return 0.0;
  const double limit = std::exp(-lambda);
  double p = 1.0;
  int k = -1;
  do {
    ++k;
    p *= Uniform(state);
  } while (p > limit);
  return k;
}

// A linear streak of the given length and angle, centred: the segment is sampled densely
// and splatted bilinearly into the kernel, which is then normalised.
cv::Mat MotionBlurKernel(double length_px, double angle_rad) {
  const int half = static_cast<int>(std::ceil(length_px / 2.0)) + 1;
  const int n = 2 * half + 1;
  cv::Mat k = cv::Mat::zeros(n, n, CV_32F);
  const int samples = static_cast<int>(std::ceil(length_px * 8.0));
  for (int i = 0; i <= samples; ++i) {
    const double t = (double(i) / samples - 0.5) * length_px;
    const double x = half + t * std::cos(angle_rad), y = half + t * std::sin(angle_rad);
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float fx = float(x - x0), fy = float(y - y0);
    k.at<float>(y0, x0) += (1 - fx) * (1 - fy);
    k.at<float>(y0, x0 + 1) += fx * (1 - fy);
    k.at<float>(y0 + 1, x0) += (1 - fx) * fy;
    k.at<float>(y0 + 1, x0 + 1) += fx * fy;
  }
  k /= cv::sum(k)[0];
  return k;
}

// The irradiance after the optics' blur, in electrons once multiplied by `scale`. Without
// blur the radiance is read in place (scale: electrons per radiance); a blurred copy never
// shares radiance's buffer, so the input stays untouched.
cv::Mat BlurredIrradiance(const cv::Mat& radiance, const SensorModel& s, double& scale) {
  if (!(s.defocus_sigma_px > 0.0 || s.motion_blur_px >= 1.0)) {
    scale = s.electrons_per_radiance;
    return radiance;
  }
  cv::Mat e;
  radiance.convertTo(e, CV_32F, s.electrons_per_radiance);
  scale = 1.0;
  if (s.defocus_sigma_px > 0.0) cv::GaussianBlur(e, e, cv::Size(), s.defocus_sigma_px);
  if (s.motion_blur_px >= 1.0)
    cv::filter2D(e, e, -1, MotionBlurKernel(s.motion_blur_px, s.motion_blur_angle_rad), cv::Point(-1, -1), 0,
                 cv::BORDER_REPLICATE);
  return e;
}

}  // namespace

std::expected<void, core::InputError> SensorModel::Validate() const {
  for (auto [name, v] : {std::pair{"electrons_per_radiance", electrons_per_radiance},
                         {"gain_dn_per_electron", gain_dn_per_electron},
                         {"full_well_electrons", full_well_electrons}}) {
    if (!(v > 0.0 && std::isfinite(v)))
      return std::unexpected(core::FieldError(name, fmt::format("must be positive (got {})", v)));
  }
  for (auto [name, v] : {std::pair{"read_noise_electrons", read_noise_electrons},
                         {"black_level_dn", black_level_dn},
                         {"defocus_sigma_px", defocus_sigma_px},
                         {"motion_blur_px", motion_blur_px}}) {
    if (!(v >= 0.0 && std::isfinite(v)))
      return std::unexpected(core::FieldError(name, fmt::format("must be >= 0 (got {})", v)));
  }
  return {};
}

cv::Mat ApplySensor(const cv::Mat& radiance, const SensorModel& s) {
  cv::Mat out;
  ApplySensor(radiance, s, out);
  return out;
}

void ApplySensor(const cv::Mat& radiance, const SensorModel& s, cv::Mat& out) {
  CV_Assert(radiance.type() == CV_32F);
  double scale = 1.0;
  const cv::Mat e = BlurredIrradiance(radiance, s, scale);
  const int depth = s.format == PixelFormat::kU8 ? CV_8U : s.format == PixelFormat::kU16 ? CV_16U : CV_32F;
  const double max_dn = s.format == PixelFormat::kU8 ? 255.0 : s.format == PixelFormat::kU16 ? 65535.0 : 1e30;
  out.create(e.size(), depth);
  const std::uint64_t key = Mix(s.seed) ^ Mix(s.frame_index + 0x5851F42D4C957F2Dull);
  tbb::parallel_for(0, e.rows, [&](int y) {
    const float* src = e.ptr<float>(y);
    std::uint64_t state = key ^ Mix(static_cast<std::uint64_t>(y));  // one stream per row
    const std::array<float, 65536>& quantiles = NormalQuantiles();
    std::uint64_t bits = 0;
    int left = 0;
    auto gaussian = [&]() {  // four 16-bit draws per generator step
      if (left == 0) {
        state = Mix(state);
        bits = state;
        left = 4;
      }
      const float g = quantiles[bits & 0xFFFF];
      bits >>= 16;
      --left;
      return static_cast<double>(g);
    };
    for (int x = 0; x < e.cols; ++x) {
      const double mean = std::max(0.0, src[x] * scale);
      double electrons;
      if (mean == 0.0) {  // black sky: read noise only
        electrons = s.read_noise_electrons * gaussian();
      } else if (s.shot_noise && mean > 30.0) {
        // Normal limit of the Poisson: shot and read noise add their variances.
        electrons = mean + std::sqrt(mean + s.read_noise_electrons * s.read_noise_electrons) * gaussian();
        electrons = std::min(electrons, s.full_well_electrons);
      } else {
        electrons = s.shot_noise ? Poisson(mean, state) : mean;
        electrons = std::min(electrons, s.full_well_electrons) + s.read_noise_electrons * gaussian();
      }
      const double dn = std::clamp(electrons * s.gain_dn_per_electron + s.black_level_dn, 0.0, max_dn);
      if (depth == CV_8U) {
        out.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(dn + 0.5);  // dn >= 0
      } else if (depth == CV_16U) {
        out.ptr<std::uint16_t>(y)[x] = static_cast<std::uint16_t>(dn + 0.5);
      } else {
        out.ptr<float>(y)[x] = static_cast<float>(dn);
      }
    }
  });
}

}  // namespace homing::sim
