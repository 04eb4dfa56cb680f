// Running a campaign: one `homing run` process per run, `jobs` at a time, each run's row
// written when its process exits; SIGINT / SIGTERM kill the running ones (redone by the
// next invocation) and the table is written from the finished rows.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <thread>

#include "campaign_internal.hpp"
#include "homing/core/atomic_file.hpp"
#include "homing/scenarios/exit_codes.hpp"

namespace homing::scenarios {
namespace {

volatile std::sig_atomic_t g_campaign_stop = 0;
void OnStopSignal(int) { g_campaign_stop = 1; }

// SIGINT and SIGTERM set the stop flag while the campaign runs (no SA_RESTART: waitpid
// returns), the previous handlers come back after.
class StopSignals {
 public:
  StopSignals() {
    g_campaign_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// Starts `homing run` for one run, its output into log.txt; it dies with the campaign
// (a killed campaign leaves no orphan that would write a row later).
pid_t Launch(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) ::dup2(fd, 1), ::dup2(fd, 2), ::close(fd);
  ::execv(argv[0], argv.data());
  ::_exit(127);
}

struct Running {
  pid_t pid = 0;
  int index = 0;
  CampaignDraw draw;
  std::chrono::steady_clock::time_point start;
};

std::expected<void, core::Error> CheckOrWriteCampaignJson(const CampaignConfig& c, const std::filesystem::path& out) {
  const auto file = out / "campaign.json";
  std::error_code ec;
  if (std::filesystem::exists(file, ec)) {
    const auto j = campaign::ReadJson(file);
    if (!j || !j->is_object() || j->value("fingerprint", "") != c.fingerprint)
      return std::unexpected(core::Error::BadInput(core::InputError{
          file, 0, 0, "fingerprint",
          "the folder holds the runs of another campaign (or of this file before an edit): use another --out"}));
    return {};
  }
  std::filesystem::create_directories(out / "runs", ec);
  if (auto ok = core::WriteFileAtomically(file, campaign::CampaignJson(c).dump(2) + "\n"); !ok)
    return std::unexpected(core::Error::Io(ok.error(), file));
  return {};
}

int ExitCodeOf(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

}  // namespace

namespace {

// absolute() throws only when the working folder is gone; the path as given is the fallback.
std::filesystem::path AbsoluteOrSelf(const std::filesystem::path& p) {
  std::error_code ec;
  auto abs = std::filesystem::absolute(p, ec);
  return ec ? p : abs;
}

struct Pool {
  const CampaignConfig& config;
  const std::filesystem::path& out;
  const CampaignOptions& options;
  CampaignResult result;
  std::vector<Running> running;
  double seconds_done = 0.0;
  int threads = 1;

  std::expected<void, core::Error> Start(int index) {
    auto draw = DrawRun(config, index);
    if (!draw) return std::unexpected(core::Error::Internal(fmt::format("run {}: {}", index, draw.error())));
    const auto dir = campaign::RunDir(out, index);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (auto ok = core::WriteFileAtomically(dir / "scenario.yaml", draw->scenario_yaml); !ok)
      return std::unexpected(core::Error::Io(ok.error(), dir / "scenario.yaml"));
    const std::vector<std::string> args{options.homing_exe.string(),
                                        "--threads",
                                        std::to_string(threads),
                                        "run",
                                        "--quiet",
                                        "--no-plots",
                                        (dir / "scenario.yaml").string(),
                                        "--out",
                                        dir.string(),
                                        "--relative-to",
                                        AbsoluteOrSelf(config.scenario).parent_path().string()};
    const pid_t pid = Launch(args, dir / "log.txt");
    if (pid < 0) return std::unexpected(core::Error::Internal(fmt::format("run {}: fork failed", index)));
    running.push_back({pid, index, std::move(*draw), std::chrono::steady_clock::now()});
    return {};
  }

  // One run's process has exited: its row (unless the campaign stopped it).
  std::expected<void, core::Error> Finish(std::size_t k, int status, int remaining) {
    Running r = std::move(running[k]);
    running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    // A run the stop killed (or that died of the terminal's Ctrl-C) is redone next time; one
    // that ended on its own before the stop reached it keeps its row.
    if (g_campaign_stop && WIFSIGNALED(status)) return {};
    const int code = ExitCodeOf(status);
    if (code == kExitInterrupted) {  // the run stopped itself on a signal: partial, so no row; redone next time
      result.interrupted = true;
      return {};
    }
    if (code == 127)  // exec failed: no run happened, nothing to record
      return std::unexpected(
          core::Error::Internal(fmt::format("run {}: could not start {} (see {})", r.index, options.homing_exe.string(),
                                            (campaign::RunDir(out, r.index) / "log.txt").string())));
    const auto dir = campaign::RunDir(out, r.index);
    const nlohmann::json row = campaign::MakeRow(config, r.index, code, r.draw, dir);
    if (auto ok = core::WriteFileAtomically(dir / "row.json", row.dump(2) + "\n"); !ok)
      return std::unexpected(core::Error::Io(ok.error(), dir / "row.json"));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
    seconds_done += s, ++result.finished, result.failed += code != 0;
    if (!options.quiet) {
      const double eta_min = seconds_done / result.finished * remaining / std::max(1, options.jobs) / 60.0;
      fmt::print("[campaign {}] {} done, {} to go: run {} {} in {:.1f} s, ETA {:.1f} min\n", config.name,
                 result.finished, remaining, r.index, row["status"].get<std::string>(), s, eta_min);
      std::fflush(stdout);
    }
    return {};
  }
};

}  // namespace

std::expected<CampaignResult, core::Error> RunCampaign(const CampaignConfig& config,
                                                       const std::filesystem::path& out_dir,
                                                       const CampaignOptions& options) {
  if (options.jobs < 1 || options.jobs > 256 || options.shards < 1 || options.shard < 1 ||
      options.shard > options.shards)
    return std::unexpected(core::Error::BadInput("need 1 <= jobs <= 256 and 1 <= K <= N in --shard K/N"));
  if (auto ok = CheckOrWriteCampaignJson(config, out_dir); !ok) return std::unexpected(ok.error());
  Pool pool{config, out_dir, options, {}, {}, 0.0, 1};
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  pool.threads = options.threads_per_run > 0 ? options.threads_per_run : std::max(1, cores / options.jobs);
  std::vector<int> pending;
  std::error_code ec;
  for (int i = options.shard - 1; i < config.runs; i += options.shards) {
    if (std::filesystem::exists(campaign::RunDir(out_dir, i) / "row.json", ec))
      ++pool.result.skipped;
    else
      pending.push_back(i);
  }
  std::reverse(pending.begin(), pending.end());  // popped from the back: index order
  StopSignals signals;
  bool killed = false;
  while ((!pending.empty() && !g_campaign_stop) || !pool.running.empty()) {
    while (!g_campaign_stop && !pending.empty() && static_cast<int>(pool.running.size()) < options.jobs) {
      if (auto ok = pool.Start(pending.back()); !ok) return std::unexpected(ok.error());
      pending.pop_back();
    }
    if (g_campaign_stop && !killed) {
      for (const auto& r : pool.running) ::kill(r.pid, SIGTERM);
      killed = true;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (std::size_t k = 0; k < pool.running.size(); ++k)
      if (pool.running[k].pid == pid) {
        const int remaining = static_cast<int>(pending.size() + pool.running.size()) - 1;
        if (auto ok = pool.Finish(k, status, remaining); !ok) return std::unexpected(ok.error());
        break;
      }
  }
  pool.result.interrupted = g_campaign_stop != 0;
  if (options.shards == 1) {
    auto table = MergeCampaign({out_dir}, out_dir);
    if (!table) return std::unexpected(table.error());
    pool.result.table = *table;
  }
  return pool.result;
}

std::expected<std::filesystem::path, core::Error> MergeCampaign(const std::vector<std::filesystem::path>& dirs,
                                                                const std::filesystem::path& out_dir) {
  if (dirs.empty()) return std::unexpected(core::Error::BadInput("merge: no campaign folders given"));
  nlohmann::json campaign;
  std::map<int, nlohmann::json> rows;
  for (const auto& dir : dirs) {
    const auto file = dir / "campaign.json";
    const nlohmann::json j = campaign::ReadJson(file).value_or(nlohmann::json());
    if (!j.is_object() || !j.contains("fingerprint"))
      return std::unexpected(core::Error::BadInput(
          core::InputError{file, 0, 0, "", "missing or not a campaign.json (not a campaign folder)"}));
    if (campaign.is_null())
      campaign = j;
    else if (j["fingerprint"] != campaign["fingerprint"])
      return std::unexpected(core::Error::BadInput(core::InputError{
          file, 0, 0, "fingerprint", fmt::format("another campaign than {}'s", dirs.front().string())}));
    auto found = campaign::ReadRows(dir);
    if (!found) return std::unexpected(found.error());
    for (auto& [i, row] : *found) {
      if (i < 0 || i >= campaign["runs"].get<int>())
        return std::unexpected(core::Error::BadInput(core::InputError{
            campaign::RunDir(dir, i) / "row.json", 0, 0, "index", fmt::format("{} is outside the campaign", i)}));
      if (auto it = rows.find(i); it != rows.end() && it->second != row)
        return std::unexpected(core::Error::BadInput(core::InputError{
            campaign::RunDir(dir, i) / "row.json", 0, 0, "", "run differs from the same run in another folder"}));
      rows.emplace(i, std::move(row));
    }
  }
  return campaign::WriteTable(campaign, rows, out_dir);
}

}  // namespace homing::scenarios
