#pragma once
// ViSP's template tracker (vpTemplateTrackerZNCCForwardAdditional, an affine or a
// translation warp) behind a C++17 boundary: the peer of homing's affine stage (seed 000
// 5.4) in the rover kinds. Only std and Eigen types cross this header.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace homing::visp {

// 8-bit grey, row stride in bytes.
struct GreyView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0, stride = 0;
};

// ViSP's settings by their names (vpTemplateTracker). The defaults are ViSP's own.
struct TemplateTrackerSettings {
  int box_px = 21;             // the template: a square of two triangles around the designated pixel
  bool affine = true;          // vpTemplateTrackerWarpAffine (else vpTemplateTrackerWarpTranslation)
  int sampling = 1;            // setSampling(i, j)
  int iteration_max = 30;      // setIterationMax
  double lambda = 0.001;       // setLambda
  int pyramid_levels = 0;      // setPyramidal(levels, 1) when > 1
  double min_pixels_in = 0.5;  // getRatioPixelIn() below this: lost
};

class ZnccTemplateTracker {
 public:
  // Empty (check error()) if ViSP throws or the box leaves the image.
  static std::unique_ptr<ZnccTemplateTracker> Create(const GreyView& first, const Eigen::Vector2d& centre_px,
                                                     const TemplateTrackerSettings& settings, std::string& error);
  ~ZnccTemplateTracker();
  // The template centre after tracking, or nothing when ViSP diverged, threw, or the
  // warped centre left the image (why in error()).
  std::optional<Eigen::Vector2d> Track(const GreyView& image);
  const std::string& error() const { return error_; }

 private:
  struct Impl;
  explicit ZnccTemplateTracker(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::string error_;
};

}  // namespace homing::visp
