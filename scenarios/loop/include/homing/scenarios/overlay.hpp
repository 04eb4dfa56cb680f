#pragma once
// Overlay drawing and video for the scenario runners: the tracked line model (its visible
// edges, sampled densely at the estimated pose) and the frame's moving-edge sites drawn on
// the camera image, written as an MP4 through OpenCV's FFmpeg backend. The video is
// written under a temporary name and renamed when closed, so a crash leaves no truncated
// file under the final name.
#include <expected>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "homing/core/error.hpp"
#include "homing/core/se3.hpp"
#include "homing/tracker/edge/edge_pyramid_modality.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::scenarios {

// Grey (8U/16U/32F) or BGR image to an 8-bit BGR canvas.
cv::Mat ToBgr8(const cv::Mat& image);

// The model's visible edges at cMo (1 px samples, exact visibility) in `color`.
void DrawEdgeModel(cv::Mat& bgr, const tracker::edge::EdgeModality& modality, const core::SE3& cMo,
                   const cv::Scalar& color);
// Each site: its match in green when found, the site in red when not.
void DrawSites(cv::Mat& bgr, const std::vector<tracker::edge::EdgeSite>& sites);
// The caption at the top, wrapped at its fields' double spaces so that every line fits
// the frame (CaptionLines: the lines for a frame width_px wide).
void DrawCaption(cv::Mat& bgr, const std::string& text);
std::vector<std::string> CaptionLines(const std::string& text, int width_px);
// The camera image with the band's model at the pose, its edge sites (where the band
// has the edge modality) and a caption.
cv::Mat DrawTrackedFrame(const cv::Mat& image, const tracker::ModelTracker& tracker, int level, const core::SE3& cMo,
                         const std::string& caption);

class OverlayVideo {
 public:
  // Opens `path` (an .mp4) for frames of `size` at `fps`.
  static std::expected<OverlayVideo, std::string> Open(const std::filesystem::path& path, double fps, cv::Size size);
  OverlayVideo(OverlayVideo&&) = default;
  OverlayVideo& operator=(OverlayVideo&&) = default;
  ~OverlayVideo();

  void Write(const cv::Mat& bgr);
  // Finishes the file and moves it to its final name.
  std::expected<void, std::string> Close();
  // Close() for an optional video, as a run's I/O error.
  static std::expected<void, core::Error> CloseIfOpen(std::optional<OverlayVideo>& video);

 private:
  OverlayVideo() = default;
  std::filesystem::path path_, temp_path_;
  cv::Size size_;
  std::unique_ptr<cv::VideoWriter> writer_;
};

}  // namespace homing::scenarios
