#include "homing/tracker/target/profile_features.hpp"

#include <algorithm>

namespace homing::tracker::target {

std::expected<ProfileExtractor, std::string> ParseProfileExtractor(const std::string& name) {
  for (ProfileExtractor e : {ProfileExtractor::kHV, ProfileExtractor::kHVMean, ProfileExtractor::kHVMeanGradient})
    if (name == ToString(e)) return e;
  return std::unexpected("unknown feature extractor '" + name + "' (one of: HV, HVMean, HVMeanGradient)");
}

std::string_view ToString(ProfileExtractor extractor) {
  switch (extractor) {
    case ProfileExtractor::kHV:
      return "HV";
    case ProfileExtractor::kHVMean:
      return "HVMean";
    case ProfileExtractor::kHVMeanGradient:
      return "HVMeanGradient";
  }
  return "?";
}

int FeatureLength(ProfileExtractor extractor, int width_px, int height_px) {
  const int n = width_px + height_px;
  return extractor == ProfileExtractor::kHVMeanGradient ? std::max(0, n - 3) : n;
}

int FinishProfile(ProfileExtractor extractor, int width_px, int height_px, float* v) {
  const int n = width_px + height_px;
  if (extractor == ProfileExtractor::kHV) return n;
  // HVMean (appendix): divided by width + height, then stretched to 0..100 over both profiles.
  const float per = 1.0f / float(n);
  float lo = v[0] * per, hi = lo;
  for (int i = 0; i < n; ++i) v[i] *= per, lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
  const float range = hi - lo;
  for (int i = 0; i < n; ++i) v[i] = range > 0.0f ? 100.0f * (v[i] - lo) / range : 0.0f;
  if (extractor == ProfileExtractor::kHVMean) return n;
  // HVMeanGradient (appendix): v[i] + v[i+1] - v[i+2] - v[i+3] along the concatenated vector.
  for (int i = 0; i + 3 < n; ++i) v[i] = v[i] + v[i + 1] - v[i + 2] - v[i + 3];
  return std::max(0, n - 3);
}

std::vector<float> ExtractProfile(const cv::Mat& region, ProfileExtractor extractor) {
  cv::Mat f;
  region.convertTo(f, CV_32F);
  std::vector<float> v(static_cast<std::size_t>(f.rows + f.cols), 0.0f);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) {
      const float p = f.at<float>(r, c);
      v[r] += p, v[f.rows + c] += p;  // horizontal profile (rows' sums), then vertical (columns')
    }
  v.resize(FinishProfile(extractor, f.cols, f.rows, v.data()));
  return v;
}

ProfileImage::ProfileImage(const cv::Mat& grey) : cols_(grey.cols), rows_(grey.rows) {
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  row_prefix_.assign(static_cast<std::size_t>(rows_) * (cols_ + 1), 0.0);
  col_prefix_.assign(static_cast<std::size_t>(rows_ + 1) * cols_, 0.0);
  for (int y = 0; y < rows_; ++y) {
    const float* p = f.ptr<float>(y);
    double* row = row_prefix_.data() + static_cast<std::size_t>(y) * (cols_ + 1);
    const double* above = col_prefix_.data() + static_cast<std::size_t>(y) * cols_;
    double* below = col_prefix_.data() + static_cast<std::size_t>(y + 1) * cols_;
    for (int x = 0; x < cols_; ++x) row[x + 1] = row[x] + p[x], below[x] = above[x] + p[x];
  }
}

void ProfileImage::Extract(ProfileExtractor extractor, int x, int y, int width_px, int height_px, float* out) const {
  for (int r = 0; r < height_px; ++r) {
    const double* row = row_prefix_.data() + static_cast<std::size_t>(y + r) * (cols_ + 1);
    out[r] = float(row[x + width_px] - row[x]);
  }
  const double* top = col_prefix_.data() + static_cast<std::size_t>(y) * cols_ + x;
  const double* bottom = col_prefix_.data() + static_cast<std::size_t>(y + height_px) * cols_ + x;
  for (int c = 0; c < width_px; ++c) out[height_px + c] = float(bottom[c] - top[c]);
  FinishProfile(extractor, width_px, height_px, out);
}

}  // namespace homing::tracker::target
