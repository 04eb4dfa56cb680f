#pragma once
// A run's progress and its stop request, process-wide: the runners count what they finish
// (frames in the one tracking loop, trials or drives in the kinds that run many), the
// terminal shows it (app/), and Ctrl-C asks every loop to stop at its next frame or trial
// so what was done is still written. Lock-free counters: parallel trials count at once.
#include <cstdint>

namespace homing::scenarios {

struct ProgressSnapshot {
  std::int64_t frames_done = 0;
  std::int64_t frames_expected = 0;  // 0: not known ahead (a file's sequence, an open end)
  std::int64_t tasks_done = 0;       // trials, drives, runs of a many-run kind
  std::int64_t tasks_total = 0;      // 0: the kind runs one task
};

ProgressSnapshot CurrentProgress();
void CountFrame();                       // the tracking loop: one frame tracked
void ExpectFrames(std::int64_t frames);  // a kind that knows its frame count ahead
void ExpectTasks(std::int64_t tasks);    // a many-run kind, before it starts
void CountTask();                        // one trial / drive / run finished
void ResetProgress();                    // a new run (and tests)

// Asked by SIGINT/SIGTERM (async-signal-safe: one atomic store); loops read it.
void RequestStop();
bool StopRequested();
void ClearStopRequest();

}  // namespace homing::scenarios
