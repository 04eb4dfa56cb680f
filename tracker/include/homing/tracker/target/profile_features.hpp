#pragma once
// The profile feature extractors of seed 003 (chapter 4 and its appendix) that turn a
// region of interest into the vector the RBF network stores:
//   HV: the horizontal profile (each row's sum, top to bottom) then the vertical profile
//       (each column's sum, left to right), concatenated;
//   HVMean: both profiles divided by (width + height), then range-stretched together to
//       0..100 ((v - min) / (max - min) * 100 over the whole vector; all sums equal give 0);
//   HVMeanGradient: the HVMean vector v, each entry replaced by v[i] + v[i+1] - v[i+2] -
//       v[i+3] (the appendix's worked example: a 3x3 region's 6 values give 3).
// The appendix's example (the region 1..9 row by row) is a unit test. ProfileImage keeps
// the row and column prefix sums of a frame so that a feature anywhere costs O(w + h).
#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

namespace homing::tracker::target {

enum class ProfileExtractor { kHV, kHVMean, kHVMeanGradient };
std::expected<ProfileExtractor, std::string> ParseProfileExtractor(const std::string& name);
std::string_view ToString(ProfileExtractor extractor);  // "HV", "HVMean", "HVMeanGradient"

// The vector's length for a region width_px x height_px (HVMeanGradient: width + height - 3).
int FeatureLength(ProfileExtractor extractor, int width_px, int height_px);

// The feature of a whole single-channel region (CV_8U or CV_32F), as the seed defines it.
std::vector<float> ExtractProfile(const cv::Mat& region, ProfileExtractor extractor);

// Prefix sums of one grey frame (CV_8U or CV_32F): features of any region in O(w + h).
class ProfileImage {
 public:
  explicit ProfileImage(const cv::Mat& grey);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  // The feature of the width_px x height_px region with its top-left corner at (x, y),
  // inside the frame, into out (FeatureLength entries).
  void Extract(ProfileExtractor extractor, int x, int y, int width_px, int height_px, float* out) const;

 private:
  int cols_ = 0, rows_ = 0;
  std::vector<double> row_prefix_;  // (cols + 1) per row: sum of the row's first x pixels
  std::vector<double> col_prefix_;  // (rows + 1) x cols: row y holds each column's sum above y
};

// From the two raw profiles (rows' sums then columns' sums, in place) to the extractor's
// vector; returns the length written (the profiles' buffer holds width + height values).
int FinishProfile(ProfileExtractor extractor, int width_px, int height_px, float* profiles);

}  // namespace homing::tracker::target
