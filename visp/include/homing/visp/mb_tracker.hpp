#pragma once
// ViSP's vpMbGenericTracker behind a C++17 boundary: the peer of homing's edge tracker in
// `homing bench edge` and the oracle of the mbt/cube test. ViSP 3.5's headers do not
// build as C++20+, so this library is compiled as C++17 and only std and Eigen types
// cross this header (an Impl holds the ViSP objects).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

namespace homing::visp {

// Moving-edge and KLT settings, ViSP's names and units (vpMe, vpKltOpencv).
struct VispMbSettings {
  bool edge = true;
  bool klt = false;
  // vpMe
  int me_range = 7;
  double me_sample_step = 4.0;
  double me_threshold = 5000.0;  // likelihood threshold (ViSP 3.5: not normalised)
  int me_mask_size = 5;
  int me_mask_number = 180;
  double me_mu1 = 0.5, me_mu2 = 0.5;
  // vpKltOpencv
  int klt_max_features = 300;
  int klt_window_size = 5;
  double klt_quality = 0.01;
  double klt_min_distance = 5.0;
  double klt_harris = 0.01;
  int klt_block_size = 3;
  int klt_pyramid_levels = 3;
  int klt_mask_border = 5;
  // Faces and clipping
  double angle_appear_deg = 65.0, angle_disappear_deg = 75.0;
  double near_clipping_m = 0.01, far_clipping_m = 100.0;
  bool fov_clipping = true;
  bool scanline_visibility = true;
  int max_iterations = 30;  // vpMbTracker::setMaxIter
};

struct VispPinhole {
  double px = 0, py = 0, u0 = 0, v0 = 0;  // no distortion
};

class VispMbTracker {
 public:
  VispMbTracker();
  ~VispMbTracker();
  VispMbTracker(VispMbTracker&&) noexcept;
  VispMbTracker& operator=(VispMbTracker&&) noexcept;

  // Each returns false and sets error() if ViSP throws. Images: 8-bit grey, row stride in bytes.
  bool Configure(const VispMbSettings& settings, const VispPinhole& camera, const std::string& cao_path);
  // The same from a ViSP tracker configuration file (camera, vpMe, KLT, faces, as in
  // ViSP's mbt examples), with the EDGE and/or KLT features.
  bool ConfigureFromXml(bool edge, bool klt, const std::string& xml_path, const std::string& cao_path);
  bool Initialize(const std::uint8_t* grey, int width, int height, int stride, const Eigen::Matrix4d& cMo);
  // Switches to another .cao (and settings) at the current pose (a model switch).
  bool Reload(const std::uint8_t* grey, int width, int height, int stride, const VispMbSettings& settings,
              const std::string& cao_path);
  bool Track(const std::uint8_t* grey, int width, int height, int stride);

  Eigen::Matrix4d pose() const;  // cMo
  VispPinhole camera() const;
  int edge_features() const;
  const std::string& error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A ViSP .pos file (vpPoseVector: t then theta-u, one value per line) as cMo; false if unreadable.
bool VispReadPosFile(const std::string& path, Eigen::Matrix4d* cMo, std::string* error);

}  // namespace homing::visp
