#pragma once
// The terminal side of a run's progress (scenarios/run_progress.hpp): a line redrawn in
// place on a terminal (frames or runs, rate, ETA), plain lines every 10 s otherwise, none
// with --quiet; and SIGINT/SIGTERM turned into a stop request (a second one kills).
#include <atomic>
#include <chrono>
#include <thread>

namespace homing::app {

// Until destroyed, a thread draws the progress on stderr.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

 private:
  void Draw(bool final) const;

  bool tty_ = false;
  std::chrono::steady_clock::time_point start_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// SIGINT and SIGTERM request a stop (the run ends at its next frame or trial and writes
// what it did); the handler then restores the default, so a second Ctrl-C kills.
void StopOnSignals();

}  // namespace homing::app
