#pragma once
// Ray-traced images of a models::RayScene with exact ground truth: per pixel radiance
// through the sensor model, ray distance, and the part id; Embree 16-wide packets on all
// cores (TBB). The camera is one of core's models (pinhole with distortion, CAHVOR,
// CAHVORE) defined in its own camera frame, placed by wMc.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/camera.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/sim/lighting.hpp"
#include "homing/sim/sensor.hpp"

namespace homing::sim {

struct RenderOptions {
  int supersampling = 2;       // s x s multi-jittered samples per pixel (antialiasing; 1: the pixel centre)
  bool star_field = false;     // sparse stars instead of black space
  int threads = 0;             // 0: all cores
  float mli_roughness = 0.3f;  // amplitude of the crinkled-film normal perturbation
  float mli_cell_m = 0.004f;   // size of the film's crinkles (mock-up metres, ~20 cm real)
};

struct RenderOutput {
  cv::Mat image;     // the sensor's output (CV_8U, CV_16U or CV_32F)
  cv::Mat radiance;  // CV_32F, before the sensor
  cv::Mat range;     // CV_32F, distance from the projection centre along the pixel-centre ray; +inf on background
  cv::Mat id;        // CV_16U, 0 background, else 1 + global part index (see part_labels)
  std::vector<std::string> part_labels;  // label of id k+1: "object/part"
};

// Precomputed rays of a camera (per sample), so a frame only transforms and traces them.
class Renderer {
 public:
  // The image is the camera's size.
  explicit Renderer(core::Camera camera, RenderOptions options = {});

  // Renders the committed scene from camera pose wMc.
  RenderOutput Render(const models::RayScene& scene, const core::SE3& wMc, const Lighting& lighting,
                      const SensorModel& sensor) const;
  // The same into `out`, reusing its buffers: a frame loop allocates nothing (fresh
  // pages cost more than the shading on a virtual machine).
  void Render(const models::RayScene& scene, const core::SE3& wMc, const Lighting& lighting, const SensorModel& sensor,
              RenderOutput& out) const;
  // Primary rays only (no shading, shadows or sensor): the benchmark's ceiling.
  void TracePrimaryOnly(const models::RayScene& scene, const core::SE3& wMc) const;
  // Primary rays and, from every hit, one shadow ray per shadow-casting sun (no shading
  // or sensor): what the ray tracer alone costs for a frame with shadows.
  void TraceRaysOnly(const models::RayScene& scene, const core::SE3& wMc, const Lighting& lighting) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const RenderOptions& options() const { return options_; }
  const core::Camera& camera() const { return camera_; }

  // The precomputed rays, camera frame, 16 lanes per block (structure of arrays, so a
  // frame rotates them into the world in vector registers), each image row padded to
  // whole blocks. A central camera's origins are all zero and are not read.
  struct alignas(64) RayBlock16 {
    std::array<float, 16> dx{}, dy{}, dz{};  // 0 where the lens model has no ray, and in the padding
    std::array<float, 16> ox{}, oy{}, oz{};
  };
  struct CameraRays {
    std::vector<RayBlock16> blocks;  // row after row
    int lanes_per_row = 0;           // width * samples per pixel
    int blocks_per_row = 0;
    bool central = true;
  };

 private:
  core::Camera camera_;
  int width_, height_;
  RenderOptions options_;
  float pixel_angle_rad_ = 1e-3f;  // at the image centre
  CameraRays samples_;             // s*s per pixel, grouped per pixel
  CameraRays centres_;             // one per pixel (the ground-truth ray)
};

}  // namespace homing::sim
