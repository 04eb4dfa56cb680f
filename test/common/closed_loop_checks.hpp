#pragma once
// Checks shared by the closed-loop suites.
#include <gtest/gtest.h>

#include "homing/scenarios/closed_loop.hpp"
#include "homing/servo/approach_planner.hpp"

namespace homing::testutil {

// Each phase ends on the planner's settle frames (servo::ApproachGeometry's default, 3), all
// NORMAL: an UNCERTAIN pose keeps the servo going but never ends a phase nor declares the dock.
inline void ExpectPhasesEndOnConfidentFrames(const scenarios::ClosedLoopRun& run) {
  const int settle = servo::ApproachGeometry{}.settle_frames;
  int end = 0;
  for (const auto& p : run.phases) {
    end += p.frames;
    ASSERT_LE(end, static_cast<int>(run.frames.size()));
    for (int k = end - settle; k < end; ++k)
      EXPECT_EQ(run.frames[k].record.state, homing::scenarios::FrameState::kNormal) << p.name << " " << k;
  }
}

}  // namespace homing::testutil
