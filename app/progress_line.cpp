#include "progress_line.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <string>

#include "homing/scenarios/run_progress.hpp"

namespace homing::app {
namespace {

std::string Clock(double s) {
  const int t = static_cast<int>(s + 0.5);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
                   : fmt::format("{:02}:{:02}", t / 60, t % 60);
}

// "runs 3/40 (0.21/s) | frames 1234 | 01:23 elapsed, ETA 02:40"
std::string Text(const scenarios::ProgressSnapshot& p, double elapsed_s) {
  const auto rate = [&](std::int64_t n) { return elapsed_s > 0 ? n / elapsed_s : 0.0; };
  std::string s;
  double eta_s = -1.0;
  if (p.tasks_total > 0) {
    s = fmt::format("runs {}/{} ({:.2f}/s) | frames {}", p.tasks_done, p.tasks_total, rate(p.tasks_done),
                    p.frames_done);
    if (p.tasks_done > 0) eta_s = (p.tasks_total - p.tasks_done) / rate(p.tasks_done);
  } else if (p.frames_expected > 0) {
    s = fmt::format("frame {}/{} ({:.1f}/s)", p.frames_done, p.frames_expected, rate(p.frames_done));
    if (p.frames_done > 0) eta_s = std::max<std::int64_t>(0, p.frames_expected - p.frames_done) / rate(p.frames_done);
  } else {
    s = fmt::format("frame {} ({:.1f}/s)", p.frames_done, rate(p.frames_done));
  }
  s += " | " + Clock(elapsed_s) + " elapsed";
  if (eta_s >= 0) s += ", ETA " + Clock(eta_s);
  if (scenarios::StopRequested()) s += " | stopping: finishing the current frame";
  return s;
}

extern "C" void OnStopSignal(int sig) {
  scenarios::RequestStop();
  std::signal(sig, SIG_DFL);  // a second Ctrl-C ends the process at once
}

}  // namespace

ProgressLine::ProgressLine(bool enabled) : tty_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {
  if (!enabled) return;
  thread_ = std::thread([this] {
    auto last = std::chrono::steady_clock::now();
    while (!done_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      const auto now = std::chrono::steady_clock::now();
      if (tty_ || now - last >= std::chrono::seconds(10)) Draw(false), last = now;
    }
  });
}

ProgressLine::~ProgressLine() {
  if (!thread_.joinable()) return;
  done_ = true;
  thread_.join();
  Draw(true);
}

void ProgressLine::Draw(bool final) const {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string text = Text(scenarios::CurrentProgress(), s);
  if (tty_)
    fmt::print(stderr, "\r\033[K{}{}", text, final ? "\n" : "");
  else
    fmt::print(stderr, "homing: {}\n", text);
  std::fflush(stderr);
}

void StopOnSignals() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

}  // namespace homing::app
