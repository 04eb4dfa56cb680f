#include "homing/scenarios/run_progress.hpp"

#include <atomic>

#include "homing/core/stop_request.hpp"

namespace homing::scenarios {
namespace {
std::atomic<std::int64_t> g_frames{0}, g_frames_expected{0}, g_tasks{0}, g_tasks_total{0};
}  // namespace

ProgressSnapshot CurrentProgress() {
  return {g_frames.load(std::memory_order_relaxed), g_frames_expected.load(std::memory_order_relaxed),
          g_tasks.load(std::memory_order_relaxed), g_tasks_total.load(std::memory_order_relaxed)};
}
void CountFrame() { g_frames.fetch_add(1, std::memory_order_relaxed); }
void ExpectFrames(std::int64_t frames) { g_frames_expected.store(frames, std::memory_order_relaxed); }
void ExpectTasks(std::int64_t tasks) { g_tasks_total.store(tasks, std::memory_order_relaxed); }
void CountTask() { g_tasks.fetch_add(1, std::memory_order_relaxed); }
void ResetProgress() { g_frames = 0, g_frames_expected = 0, g_tasks = 0, g_tasks_total = 0; }

void RequestStop() { core::RequestStop(); }
bool StopRequested() { return core::StopRequested(); }
void ClearStopRequest() { core::ClearStopRequest(); }

}  // namespace homing::scenarios
