#include "homing/scenarios/run_summary.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "homing/core/atomic_file.hpp"

namespace homing::scenarios {

nlohmann::json StatsJson(const std::vector<double>& v, bool absolute) {
  double mean = 0, max = 0, sd = 0;
  if (!v.empty()) {
    for (double x : v) {
      const double a = absolute ? std::abs(x) : x;
      mean += a;
      max = std::max(max, a);
    }
    mean /= v.size();
    for (double x : v) sd += std::pow((absolute ? std::abs(x) : x) - mean, 2);
    sd = std::sqrt(sd / v.size());
  }
  return {{"mean", mean}, {"max", max}, {"sd", sd}};
}

nlohmann::json PoseErrorJson(const std::vector<double> (&e)[6]) {
  nlohmann::json j;
  const char* names[6] = {"x_pct", "y_pct", "z_pct", "rot_x_deg", "rot_y_deg", "rot_z_deg"};
  for (int i = 0; i < 6; ++i) j[names[i]] = StatsJson(e[i], true);
  return j;
}

std::expected<void, std::string> WritePngAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", image, png)) return std::unexpected(fmt::format("{}: PNG encoding failed", path.string()));
  return core::WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace homing::scenarios
