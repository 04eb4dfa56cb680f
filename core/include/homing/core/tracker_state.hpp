#pragma once
// The tracker's fault-protection state machine (seed 001 section 4.6, Fig. 6). A loss
// moves NORMAL to LOST; the tracker keeps updating for up to N more updates and goes
// back to NORMAL if one of them finds the target; if the N-th still does not, it is
// FAILED and stays so until cleared (a new target designation). N = 2 by default.
#include <string_view>

namespace homing::core {

enum class TrackerState { kNormal, kLost, kFailed };
std::string_view ToString(TrackerState state);

struct TrackerStatus {
  TrackerState state = TrackerState::kNormal;
  int lost_updates = 0;  // updates spent in LOST since the loss (0 when NORMAL)
};

struct TrackerStateParams {
  int max_lost_updates = 2;  // N of seed 001
};

// One tracking update: target_found is the outcome of the loss criteria (NCC score,
// stereo score, distance and cumulative position tolerances, or a tracker's quality).
TrackerStatus UpdateTrackerStatus(const TrackerStatus& status, bool target_found,
                                  const TrackerStateParams& params = {});

// Clears FAILED (and LOST) after the operator re-designates the target.
inline TrackerStatus ClearTrackerStatus() { return TrackerStatus{}; }

}  // namespace homing::core
