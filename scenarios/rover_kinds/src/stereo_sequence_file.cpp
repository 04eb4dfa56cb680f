// `kind: rover_images` and `kind: vo_images`: recorded stereo pairs, their calibration and
// the rover trackers or VO run on them.
#include <fmt/format.h>

#include "homing/core/stereo_extrinsics.hpp"
#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/rover_scenario_file.hpp"

namespace homing::scenarios {

namespace {

// calibration: {left: FILE, right: FILE, R: [9 numbers], T: [3 numbers] | extrinsics: FILE, mount_height_m,
// mount_tilt_deg}
std::expected<void, core::InputError> ReadStereoCalibration(const YamlFields& root, StereoSequenceSpec& c) {
  auto cal = root.Child("calibration");
  if (!cal) return std::unexpected(cal.error());
  HOMING_TRY(cal->AllowOnly({"left", "right", "R", "T", "extrinsics", "mount_height_m", "mount_tilt_deg"}));
  std::string left, right, extrinsics;
  HOMING_TRY(cal->Read("left", left));
  HOMING_TRY(cal->Read("right", right));
  if (left.empty()) return std::unexpected(cal->ErrorAt("left", "required (a camera file)", true));
  if (right.empty()) return std::unexpected(cal->ErrorAt("right", "required (a camera file)", true));
  c.left_camera = cal->PathOf(left), c.right_camera = cal->PathOf(right);
  for (const auto& [key, path] : {std::pair{"left", &c.left_camera}, std::pair{"right", &c.right_camera}}) {
    if (!cal->FileExists(*path))
      return std::unexpected(cal->ErrorAt(key, fmt::format("'{}' is not a readable file", path->string())));
  }
  // The defaults as they print (--print-defaults): no rotation, the right camera 20 cm right.
  std::vector<double> R{1, 0, 0, 0, 1, 0, 0, 0, 1}, T{-0.2, 0, 0};
  const bool given = cal->Raw("R").IsDefined() || cal->Raw("T").IsDefined();
  HOMING_TRY(cal->Read("R", R));
  HOMING_TRY(cal->Read("T", T));
  HOMING_TRY(cal->Read("extrinsics", extrinsics));
  if (!extrinsics.empty()) {
    if (given)
      return std::unexpected(cal->ErrorAt("extrinsics", "give either an extrinsics file or R and T, not both"));
    c.extrinsics = cal->PathOf(extrinsics);
    if (!cal->FileExists(c.extrinsics))
      return std::unexpected(
          cal->ErrorAt("extrinsics", fmt::format("'{}' is not a readable file", c.extrinsics.string())));
  }
  if (R.size() != 9) return std::unexpected(cal->ErrorAt("R", "must be 9 numbers (row-major 3x3)"));
  if (T.size() != 3) return std::unexpected(cal->ErrorAt("T", "must be 3 numbers (m)"));
  c.right_R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
  c.right_T_m = core::Vec3(T[0], T[1], T[2]);
  if (!(std::abs(c.right_R.determinant() - 1.0) < 1e-6 && (c.right_R * c.right_R.transpose()).isIdentity(1e-6)))
    return std::unexpected(cal->ErrorAt("R", "is not a rotation matrix"));
  if (auto ok = core::CheckStereoExtrinsics({c.right_R, c.right_T_m}); !ok && c.extrinsics.empty())
    return std::unexpected(cal->ErrorAt("T", ok.error()));
  HOMING_TRY(cal->Read("mount_height_m", c.mount_height_m));
  HOMING_TRY(cal->Read("mount_tilt_deg", c.mount_tilt_deg));
  if (!(std::abs(c.mount_tilt_deg) <= 89.0))
    return std::unexpected(cal->ErrorAt("mount_tilt_deg", "must be in [-89, 89]"));
  if (!(std::abs(c.mount_height_m) <= 100.0))
    return std::unexpected(cal->ErrorAt("mount_height_m", "must be in [-100, 100] m"));
  return {};
}

}  // namespace

namespace {

// left, right, first_pair, max_pairs, calibration, odometry.
std::expected<void, core::InputError> ReadSequenceFields(const YamlFields& root, StereoSequenceSpec& c) {
  std::string left, right, odometry;
  HOMING_TRY(root.Read("left", left));
  HOMING_TRY(root.Read("right", right));
  if (left.empty()) return std::unexpected(root.ErrorAt("left", "required (a printf pattern or a folder)", true));
  if (right.empty()) return std::unexpected(root.ErrorAt("right", "required (a printf pattern or a folder)", true));
  c.left = root.PathOf(left).string(), c.right = root.PathOf(right).string();
  HOMING_TRY(root.Read("first_pair", c.first_pair));
  HOMING_TRY(root.Read("max_pairs", c.max_pairs));
  if (c.first_pair < 0) return std::unexpected(root.ErrorAt("first_pair", "must be >= 0"));
  if (c.max_pairs < 2 || c.max_pairs > 100000)
    return std::unexpected(root.ErrorAt("max_pairs", "must be in [2, 100000]"));
  HOMING_TRY(ReadStereoCalibration(root, c));
  HOMING_TRY(root.Read("odometry", odometry));
  c.odometry = root.PathOf(odometry);
  std::error_code ec;
  if (!c.odometry.empty() && !std::filesystem::is_regular_file(c.odometry, ec))
    return std::unexpected(root.ErrorAt("odometry", fmt::format("'{}' is not a readable file", c.odometry.string())));
  return {};
}

}  // namespace

std::expected<RoverImagesConfig, core::InputError> ParseRoverImages(const YamlFields& root) {
  HOMING_TRY(root.AllowOnly({"kind", "name", "left", "right", "first_pair", "max_pairs", "calibration", "odometry",
                             "max_step_m", "designation", "trackers", "scale_to_focal"}));
  RoverImagesConfig c;
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSequenceFields(root, c));
  HOMING_TRY(root.Read("max_step_m", c.max_step_m));
  if (!(c.max_step_m > 0.0 && c.max_step_m <= 100.0))
    return std::unexpected(root.ErrorAt("max_step_m", "must be in (0, 100] m"));
  auto designation = root.Child("designation");
  if (!designation) return std::unexpected(designation.error());
  HOMING_TRY(designation->AllowOnly({"pixel", "min_range_m", "max_range_m"}));
  std::vector<double> px;
  HOMING_TRY(designation->Read("pixel", px));
  if (px.size() != 2 || px[0] < 0 || px[1] < 0)
    return std::unexpected(designation->ErrorAt("pixel", "required: [u, v] in the first left image", px.empty()));
  c.designated_px = core::Vec2(px[0], px[1]);
  HOMING_TRY(designation->Read("min_range_m", c.min_range_m));
  HOMING_TRY(designation->Read("max_range_m", c.max_range_m));
  if (!(c.min_range_m > 0.0 && c.max_range_m > c.min_range_m && c.max_range_m <= 1e5))
    return std::unexpected(designation->ErrorAt("max_range_m", "must exceed min_range_m > 0 (and be <= 1e5 m)"));
  HOMING_TRY(root.Read("scale_to_focal", c.scale_to_focal));
  HOMING_TRY(ReadTrackers(root, c.trackers, {FlownTracker()}));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

std::expected<VoImagesConfig, core::InputError> ParseVoImages(const YamlFields& root) {
  HOMING_TRY(root.AllowOnly(
      {"kind", "name", "left", "right", "first_pair", "max_pairs", "calibration", "odometry", "vo", "timestamps"}));
  VoImagesConfig c;
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSequenceFields(root, c));
  HOMING_TRY(ReadVoParams(root, c.vo));
  std::string timestamps;
  HOMING_TRY(root.Read("timestamps", timestamps));
  c.timestamps = root.PathOf(timestamps);
  std::error_code ec;
  if (!c.timestamps.empty() && !std::filesystem::is_regular_file(c.timestamps, ec))
    return std::unexpected(
        root.ErrorAt("timestamps", fmt::format("'{}' is not a readable file", c.timestamps.string())));
  return c;
}

}  // namespace homing::scenarios
