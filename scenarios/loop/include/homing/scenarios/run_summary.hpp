#pragma once
// What the kinds' summaries share: the summary.json statistics of per-frame errors and
// timings, and PNGs written atomically.
#include <expected>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace homing::scenarios {

// {"mean", "max", "sd"} of |x| (absolute) or x.
nlohmann::json StatsJson(const std::vector<double>& values, bool absolute);
// "error": x_pct, y_pct, z_pct, rot_x_deg, rot_y_deg, rot_z_deg from the six per-frame series.
nlohmann::json PoseErrorJson(const std::vector<double> (&errors)[6]);
// An image as PNG, written atomically.
std::expected<void, std::string> WritePngAtomically(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace homing::scenarios
