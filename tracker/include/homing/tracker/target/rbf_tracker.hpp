#pragma once
// The neural-network tracker of seed 003 (chapter 4): a region of interest around the
// designated pixel becomes a feature vector (profile_features.hpp) and the first neuron
// of an RBF network (rbf_network.hpp), with automatic counter-examples: the regions of
// the region of search at least counter_example_px from it (clutter), so that the
// neuron's field stops short of its surroundings and only the target's own few pixels
// fire. Each frame every region within the region of search about the last position is
// extracted; the hits are the regions the network recognizes (any neuron fires), its
// response. The target is where the response is strongest (the least distance over
// field), to subpixel by a parabola through its neighbours. The learning policy: a response between the weak
// and strong thresholds (3 and 10 hits) teaches a new neuron at the new position (the
// target's look changes with range and angle), with its own counter-examples; under the
// weak threshold the target is lost and the configured reaction follows: enlarge the
// region of search (up to a limit), stop, or back up.
#include <expected>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "homing/core/input_error.hpp"
#include "homing/core/types.hpp"
#include "homing/tracker/target/profile_features.hpp"
#include "homing/tracker/target/rbf_network.hpp"

namespace homing::tracker::target {

enum class LostReaction { kEnlargeSearch, kStop, kBackUp };
std::expected<LostReaction, std::string> ParseLostReaction(const std::string& name);
std::string_view ToString(LostReaction reaction);  // "enlarge_search", "stop", "back_up"

struct RbfTrackerParams {
  ProfileExtractor extractor = ProfileExtractor::kHVMean;
  int roi_width_px = 16, roi_height_px = 16;  // the region of interest
  int search_radius_px = 12;                  // the region of search: +- this about the last position
  int counter_example_px = 4;                 // the automatic counter-examples' distance
  int weak_hits = 3, strong_hits = 10;        // seed 003 chapter 5: weak < 3, strong > 10
  LostReaction lost_reaction = LostReaction::kEnlargeSearch;
  double enlarge_factor = 1.5;    // the region of search grows so per lost frame,
  int max_search_radius_px = 48;  // up to this
  RbfNetworkParams network;

  std::expected<void, core::InputError> Validate() const;
};

struct RbfUpdate {
  bool found = false;                                    // hits >= weak_hits
  core::Vec2 center_px = core::Vec2::Zero();             // the target (the last position when lost)
  int hits = 0;                                          // the regions of the region of search the network recognizes
  int firing_neurons = 0;                                // (region, neuron) firings
  bool learned = false;                                  // a neuron was committed this frame
  int neurons = 0;                                       // the target's neurons after this frame
  int search_radius_px = 0;                              // searched this frame
  LostReaction reaction = LostReaction::kEnlargeSearch;  // what the loop should do when not found
};

// One frame as the trackers see it: reduced by the target's growth (scale, clamped to
// [1, 8]) and its prefix sums, built once per frame and shared by every feature tracked
// in it (they share the scale: D0 / D* of the pair).
struct RbfFrame {
  RbfFrame(const cv::Mat& grey, double scale);
  double scale = 1.0;
  ProfileImage image;
};

class RbfTracker {
 public:
  // Trains the first neuron at center_px of a grey frame (CV_8U or CV_32F).
  static std::expected<RbfTracker, std::string> Start(const cv::Mat& grey, const core::Vec2& center_px,
                                                      const RbfTrackerParams& params);
  // scale: how much larger the target looks than when designated (e.g. D0 / D* from two
  // features, or a range from elsewhere; 1: unknown). The frame is reduced by it before
  // its regions are extracted, so that the neurons keep seeing the target at about its
  // designated size (seed 001's template scale, eq. 6, applied to the network's input).
  RbfUpdate Update(const cv::Mat& grey, double scale = 1.0) { return Update(RbfFrame(grey, scale)); }
  RbfUpdate Update(const RbfFrame& frame);

  // The designated point's estimate: the region's centre plus the designation's offset
  // from it (the region sits on whole pixels).
  core::Vec2 center_px() const { return center_px_ + scale_ * offset_px_; }
  const RbfNetwork& network() const { return network_; }
  const RbfTrackerParams& params() const { return params_; }

 private:
  RbfTracker(const RbfTrackerParams& params) : params_(params), network_(params.network) {}
  // The feature of the region with its top-left corner at (x, y), if inside.
  bool FeatureAt(const ProfileImage& image, int x, int y, std::vector<float>& out) const;
  // Learns the region at that corner as the target, after its counter-examples (a new
  // neuron even where the network recognizes it: the policy strengthens a weak response).
  bool Teach(const ProfileImage& image, int x, int y, bool even_if_recognized);
  core::Vec2 HalfRegion() const { return {0.5 * (params_.roi_width_px - 1), 0.5 * (params_.roi_height_px - 1)}; }

  RbfTrackerParams params_;
  RbfNetwork network_;
  core::Vec2 center_px_ = core::Vec2::Zero();  // the region's centre
  core::Vec2 offset_px_ = core::Vec2::Zero();  // the designated pixel from the first region's centre
  double scale_ = 1.0;                         // the last update's
  int radius_px_ = 0;
};

}  // namespace homing::tracker::target
