#include "homing/scenarios/overlay.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>
#include <system_error>

namespace homing::scenarios {

cv::Mat ToBgr8(const cv::Mat& image) {
  cv::Mat grey8;
  if (image.depth() == CV_8U) {
    grey8 = image;
  } else if (image.depth() == CV_16U) {
    image.convertTo(grey8, CV_8U, 1.0 / 257.0);
  } else {
    image.convertTo(grey8, CV_8U);
  }
  cv::Mat bgr;
  if (grey8.channels() == 1) {
    cv::cvtColor(grey8, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = grey8.clone();
  }
  return bgr;
}

void DrawEdgeModel(cv::Mat& bgr, const tracker::edge::EdgeModality& modality, const core::SE3& cMo,
                   const cv::Scalar& color) {
  const cv::Vec3b c(static_cast<uchar>(color[0]), static_cast<uchar>(color[1]), static_cast<uchar>(color[2]));
  for (const auto& s : modality.SampleVisibleEdges(cMo, 1.0)) {
    const int x = static_cast<int>(std::lround(s.pixel.x())), y = static_cast<int>(std::lround(s.pixel.y()));
    if (x >= 0 && y >= 0 && x < bgr.cols && y < bgr.rows) bgr.at<cv::Vec3b>(y, x) = c;
  }
}

void DrawSites(cv::Mat& bgr, const std::vector<tracker::edge::EdgeSite>& sites) {
  for (const auto& s : sites) {
    const core::Vec2 p = s.found ? s.match : s.pixel;
    const cv::Point q(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
    cv::circle(bgr, q, 1, s.found ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 0, 255), cv::FILLED);
  }
}

std::vector<std::string> CaptionLines(const std::string& text, int width_px) {
  auto fits = [&](const std::string& s) {
    int baseline = 0;
    return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, 0.5, 3, &baseline).width <= width_px - 16;
  };
  std::vector<std::string> lines;
  std::string line;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find("  ", start), text.size());
    const std::string field = text.substr(start, end - start);
    const std::string joined = line.empty() ? field : line + "  " + field;
    if (line.empty() || fits(joined)) {
      line = joined;
    } else {
      lines.push_back(line);
      line = field;
    }
    // A field wider than the frame by itself breaks at its words.
    while (!fits(line) && line.find(' ') != std::string::npos) {
      std::size_t cut = line.rfind(' ');
      while (cut != std::string::npos && cut > 0 && !fits(line.substr(0, cut))) cut = line.rfind(' ', cut - 1);
      if (cut == std::string::npos || cut == 0) break;
      lines.push_back(line.substr(0, cut));
      const std::size_t next = line.find_first_not_of(' ', cut);
      line = next == std::string::npos ? std::string() : line.substr(next);
    }
    start = end + 2;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

void DrawCaption(cv::Mat& bgr, const std::string& text) {
  const std::vector<std::string> lines = CaptionLines(text, bgr.cols);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const cv::Point at(8, 18 + 18 * static_cast<int>(i));
    cv::putText(bgr, lines[i], at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(bgr, lines[i], at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
}

cv::Mat DrawTrackedFrame(const cv::Mat& image, const tracker::ModelTracker& tracker, int level, const core::SE3& cMo,
                         const std::string& caption) {
  cv::Mat canvas = ToBgr8(image);
  if (const auto* edges = tracker::edge::EdgesOf(tracker.modalities(level))) {
    DrawEdgeModel(canvas, *edges, cMo, cv::Scalar(255, 200, 0));
    DrawSites(canvas, edges->sites());
  } else {  // the band's model alone, with back-face visibility
    const tracker::ModelLevel& band = tracker.config().levels.at(level);
    DrawEdgeModel(canvas, tracker::edge::EdgeModality(band.model, band.params, tracker.camera()), cMo,
                  cv::Scalar(255, 200, 0));
  }
  DrawCaption(canvas, caption);
  return canvas;
}

std::expected<void, core::Error> OverlayVideo::CloseIfOpen(std::optional<OverlayVideo>& video) {
  if (!video) return {};
  if (auto ok = video->Close(); !ok) return std::unexpected(core::Error::Io(ok.error()));
  return {};
}

std::expected<OverlayVideo, std::string> OverlayVideo::Open(const std::filesystem::path& path, double fps,
                                                            cv::Size size) {
  OverlayVideo v;
  v.path_ = path;
  v.temp_path_ = path;
  v.temp_path_.replace_filename(path.stem().string() + ".partial" + path.extension().string());
  v.size_ = size;
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  // H.264 where the FFmpeg build has an encoder for it, MPEG-4 part 2 otherwise.
  for (const int fourcc : {cv::VideoWriter::fourcc('a', 'v', 'c', '1'), cv::VideoWriter::fourcc('m', 'p', '4', 'v')}) {
    v.writer_ = std::make_unique<cv::VideoWriter>(v.temp_path_.string(), cv::CAP_FFMPEG, fourcc, fps, size, true);
    if (v.writer_->isOpened()) return v;
  }
  v.writer_.reset();
  return std::unexpected(fmt::format("{}: cannot open a video writer (OpenCV FFmpeg backend)", path.string()));
}

OverlayVideo::~OverlayVideo() {
  if (writer_ && writer_->isOpened()) {
    writer_->release();
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);  // not closed: no partial video under the final name
  }
}

void OverlayVideo::Write(const cv::Mat& bgr) {
  if (!writer_ || !writer_->isOpened()) return;
  if (bgr.size() == size_) {
    writer_->write(bgr);
  } else {
    cv::Mat resized;
    cv::resize(bgr, resized, size_);
    writer_->write(resized);
  }
}

std::expected<void, std::string> OverlayVideo::Close() {
  if (!writer_ || !writer_->isOpened()) return std::unexpected(path_.string() + ": video not open");
  writer_->release();
  writer_.reset();
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) return std::unexpected(fmt::format("{}: {}", path_.string(), ec.message()));
  return {};
}

}  // namespace homing::scenarios
