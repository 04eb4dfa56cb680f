#include "run_report.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "homing/core/atomic_file.hpp"

extern char** environ;

namespace homing::app {
namespace {

// A key number: a summary.json pointer, and its target where one is set.
struct KeySpec {
  std::string_view kind, pointer, label, op;  // op: "<=", ">=", "==" or "" (no target)
  double threshold;
  std::string_view source;
  bool optional = false;  // only some runs have it (ground truth, VO as the estimator, wheels only)
};

// The targets are the source documents' and the project's requirements, each named by its source.
constexpr KeySpec kKeys[] = {
    {"open_loop", "/tracked_frames", "frames tracked", "", 0, ""},
    {"open_loop", "/error/x_pct/max", "x error max (% of distance)", "<=", 0.08,
     "seed 004's accuracy (x, y 0.08 %, z 0.5 %, 2 deg)"},
    {"open_loop", "/error/y_pct/max", "y error max (% of distance)", "<=", 0.08,
     "seed 004's accuracy (x, y 0.08 %, z 0.5 %, 2 deg)"},
    {"open_loop", "/error/z_pct/max", "z error max (% of distance)", "<=", 0.5,
     "seed 004's accuracy (x, y 0.08 %, z 0.5 %, 2 deg)"},
    {"open_loop", "/error/rot_x_deg/max", "rotation x error max (deg)", "<=", 2.0,
     "seed 004's accuracy (x, y 0.08 %, z 0.5 %, 2 deg)"},
    {"open_loop", "/error/rot_y_deg/max", "rotation y error max (deg)", "<=", 2.0,
     "seed 004's accuracy (x, y 0.08 %, z 0.5 %, 2 deg)"},
    {"open_loop", "/error/rot_z_deg/max", "rotation z error max (deg)", "<=", 2.0,
     "seed 004's accuracy (x, y 0.08 %, z 0.5 %, 2 deg)"},
    {"open_loop", "/false_confident_frames", "false-confident frames", "==", 0, "none NORMAL beyond 1 % / 2 deg"},
    {"open_loop", "/ms_per_frame/mean", "ms per frame (track)", "", 0, ""},
    {"sequence", "/tracked_frames", "frames tracked", "", 0, ""},
    {"sequence", "/error/x_pct/mean", "x error mean (% of distance)", "", 0, "", true},
    {"sequence", "/error/z_pct/mean", "z error mean (% of distance)", "", 0, "", true},
    {"sequence", "/ms_per_frame/mean", "ms per frame (track)", "", 0, ""},
    {"closed_loop", "/frames", "frames", "", 0, ""},
    {"closed_loop", "/final_error/t_m", "final position error (m)", "<=", 0.001, "dock within 1 mm"},
    {"closed_loop", "/final_error/r_deg", "final rotation error (deg)", "<=", 0.5, "dock within 0.5 deg"},
    {"closed_loop", "/joint_limit_violations", "joint limit violations", "==", 0, "seed 004 IV.E"},
    {"closed_loop", "/false_confident_frames", "false-confident frames", "==", 0, "none NORMAL beyond 1 % / 2 deg"},
    {"closed_loop", "/loop_ms_per_frame", "ms per loop (render, track, servo, arm)", "", 0, ""},
    {"translation_sweep", "/trials", "trials", "", 0, ""},
    {"translation_sweep", "/worst_ratio_to_seed", "worst limit / seed 004 Table II", ">=", 2.0,
     "twice seed 004 Table II"},
    {"point_approach", "/tracking/reached_goal", "runs reaching the goal (tracking)", "", 0, ""},
    {"point_approach", "/improvement_factor", "error without / with tracking", ">=", 1.0, "seed 001 Table I"},
    {"rover", "/stops", "stops", "", 0, ""},
    {"rover", "/slip_pct/mean", "slip mean (%)", "", 0, ""},
    {"rover", "/wheel/drift_pct", "wheel odometry drift (%)", "", 0, ""},
    {"rover", "/estimate/drift_pct", "pose estimator drift (%)", "", 0, "", true},
    {"rover", "/vo/drift_pct", "VO drift (%)", "<=", 1.0, "under 1 % (seed 000: 2-3 %)"},
    {"rover", "/ms_per_update/mean", "ms per target update", "", 0, ""},
    {"rover_slopes", "/wheel/drift_pct_mean", "wheel drift mean (%)", "", 0, ""},
    {"rover_slopes", "/estimate/drift_pct_mean", "pose estimator drift mean (%)", "", 0, "", true},
    {"rover_slopes", "/vo/drift_pct_mean", "VO drift mean (%)", "<=", 1.0, "under 1 % (seed 000: 2-3 %)"},
    {"rover_slopes", "/vo/drift_pct_max", "VO drift max (%)", "", 0, ""},
    {"rover_slopes", "/vo/converged_pct", "VO steps converged (%)", ">=", 97.0, "at least 97 % (MER: 95-97 %)"},
    {"rover_drive", "/table[tracker=flown]/reached_goal", "flown tracker: drives reaching the goal", "", 0, ""},
    {"rover_drive", "/table[tracker=flown]/approach_error_cm/3sigma", "flown tracker: approach error 3-sigma (cm)", "",
     0, ""},
    {"rover_drive", "/designation_error_cm/rms", "designation error rms (cm)", "", 0, ""},
    {"rover_drive", "/wheel/drift_pct_mean", "wheel drift mean (%)", "", 0, ""},
    {"rover_drive", "/vo/drift_pct_mean", "VO drift mean (%)", "<=", 1.0, "under 1 %"},
    {"rover_drive", "/vo/converged_pct", "VO steps converged (%)", ">=", 97.0, "at least 97 % (MER: 95-97 %)"},
    {"rover_images", "/pairs", "stereo pairs", "", 0, ""},
    {"vo_images", "/pairs", "stereo pairs", "", 0, ""},
    {"vo_images", "/vo/steps", "VO steps", "", 0, ""},
    {"vo_images", "/vo/converged_pct", "VO steps converged (%)", ">=", 97.0, "at least 97 % (MER: 95-97 %)"},
    {"vo_images", "/vo/path_length_m", "path length (m)", "", 0, ""},
    {"vo_images", "/vo/ms_per_step/mean", "ms per VO step", "", 0, ""},
    {"nn_tracker", "/frame_rate_hz", "frame rate (Hz)", "", 0, ""},
    {"nn_tracker", "/table[name=HVMean]/reached_target", "HVMean: drives reaching the rock", "", 0, "seed 003"},
    {"nn_tracker", "/table[name=HVMean]/lost", "HVMean: lost frames", "", 0, ""},
    {"nn_tracker", "/table[name=HVMean]/confident_and_wrong_frames", "HVMean: confident and wrong frames", "==", 0,
     "no confident frame off the target"},
};

// A pointer into summary.json; a segment "list[key=value]" picks the list's item whose
// `key` is `value` (a table row by its tracker or extractor name).
std::optional<double> Lookup(const nlohmann::json& summary, std::string_view pointer) {
  const nlohmann::json* node = &summary;
  std::size_t start = 1;
  while (start <= pointer.size()) {
    const std::size_t end = std::min(pointer.find('/', start), pointer.size());
    std::string segment(pointer.substr(start, end - start));
    std::string select;
    if (const auto open = segment.find('['); open != std::string::npos && segment.back() == ']') {
      select = segment.substr(open + 1, segment.size() - open - 2);
      segment.resize(open);
    }
    if (!node->is_object() || !node->contains(segment)) return std::nullopt;
    node = &(*node)[segment];
    if (!select.empty()) {
      const std::size_t eq = select.find('=');
      const std::string key = select.substr(0, eq), value = eq == std::string::npos ? "" : select.substr(eq + 1);
      const nlohmann::json* row = nullptr;
      if (!node->is_array()) return std::nullopt;
      for (const auto& item : *node)
        if (item.is_object() && item.contains(key) && item[key].is_string() && item[key] == value) row = &item;
      if (row == nullptr) return std::nullopt;
      node = row;
    }
    start = end + 1;
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

bool Meets(double v, std::string_view op, double t) {
  if (op == "<=") return v <= t;
  if (op == ">=") return v >= t;
  return v == t;
}

// Each plot the kind's script makes: the script and the PNG's name.
struct PlotSpec {
  std::string_view kind, script, png;
};
constexpr PlotSpec kPlots[] = {
    {"open_loop", "plot_open_loop.py", "errors.png"},
    {"sequence", "plot_open_loop.py", "errors.png"},
    {"closed_loop", "plot_closed_loop.py", "closed_loop.png"},
    {"rover", "plot_rover.py", "tracking.png"},
    {"nn_tracker", "plot_nn_tracker.py", "nn_tracker.png"},
    {"vo_images", "plot_run.py", "vo_images.png"},
    {"rover_slopes", "plot_run.py", "rover_slopes.png"},
    {"rover_drive", "plot_run.py", "rover_drive.png"},
    {"point_approach", "plot_run.py", "point_approach.png"},
    {"translation_sweep", "plot_run.py", "translation_sweep.png"},
    {"rover_images", "plot_run.py", "rover_images.png"},
};

// Runs /usr/bin/python3 SCRIPT ARGS... (its output into log), waiting for it; its exit code.
int RunPython(const std::filesystem::path& script, const std::vector<std::string>& args,
              const std::filesystem::path& log) {
  std::vector<std::string> argv{"/usr/bin/python3", script.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c_argv;
  for (auto& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, c_argv[0], &actions, nullptr, c_argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void MakePlots(const RunReportInput& in, const std::string& kind, RunReport& report) {
  for (const PlotSpec& p : kPlots) {
    if (p.kind != kind) continue;
    const std::filesystem::path script = in.scripts_dir / p.script, png = in.out_dir / p.png;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(script, ec)) {
      report.plot_note =
          fmt::format("no plot: {} not found (set HOMING_SCRIPTS to homing's scripts/)", script.string());
      return;
    }
    // plot_nn_tracker.py plots its default drive (HVMean, the first surface, run 0) and names the PNG itself.
    const bool own_name = p.script == "plot_nn_tracker.py";
    std::vector<std::string> args{in.out_dir.string()};
    if (!own_name) args.push_back(png.string());
    const int rc = RunPython(script, args, in.out_dir / "plots.log");
    if (rc != 0) {
      report.plot_note = fmt::format("no plot: {} exited {} (see plots.log)", p.script, rc);
      return;
    }
    if (own_name) {
      for (const auto& e : std::filesystem::directory_iterator(in.out_dir, ec))
        if (e.path().filename().string().starts_with("nn_tracker_") && e.path().extension() == ".png")
          report.plots.push_back(e.path().filename());
    } else {
      report.plots.push_back(png.filename());
    }
  }
}

// The summary's "notes": why a run did what it did (a refused designation, the loss that
// ended a track), for the terminal and report.md as well as summary.json.
std::vector<std::string> Notes(const nlohmann::json& summary) {
  std::vector<std::string> out;
  if (const auto it = summary.find("notes"); it != summary.end() && it->is_array())
    for (const auto& n : *it)
      if (n.is_string()) out.push_back(n.get<std::string>());
  return out;
}

std::string ReportMarkdown(const RunReport& r, const RunReportInput& in) {
  const std::string kind = r.summary.value("kind", "?"), name = r.summary.value("name", "");
  std::string md = fmt::format("# {}: {}\n\n", kind, name);
  md += in.interrupted ? "**Interrupted** (Ctrl-C / SIGTERM): the numbers cover what was done.\n\n"
                       : fmt::format("Goal: **{}**{}.\n\n", r.goal_met ? "met" : "not met",
                                     in.goal_rule.empty() ? "" : " (" + in.goal_rule + ")");
  md += "| number | measured | target | met | source |\n|---|---|---|---|---|\n";
  for (const KeyNumber& k : r.numbers)
    md += fmt::format("| {} | {:.6g} | {} | {} | {} |\n", k.label, k.value, k.target.empty() ? "-" : k.target,
                      k.met ? (*k.met ? "yes" : "**no**") : "-", k.source.empty() ? "-" : k.source);
  md += "\n";
  for (const std::string& note : Notes(r.summary)) md += "- " + note + "\n";
  if (!Notes(r.summary).empty()) md += "\n";
  for (const auto& p : r.plots) md += fmt::format("![{}]({})\n\n", p.stem().string(), p.string());
  if (!r.plot_note.empty()) md += r.plot_note + "\n\n";
  md += "Files: `summary.json` (every number), `resolved_scenario.yaml` (every field, defaults marked)";
  for (const auto& f : in.files) md += ", `" + f + "`";
  return md + ".\n";
}

}  // namespace

std::vector<KeyNumber> KeyNumbers(const nlohmann::json& summary) {
  std::vector<KeyNumber> out;
  const std::string kind = summary.value("kind", "");
  for (const KeySpec& k : kKeys) {
    const auto value = k.kind == kind ? Lookup(summary, k.pointer) : std::nullopt;
    if (!value) continue;
    KeyNumber n{std::string(k.label), *value, "", std::nullopt, std::string(k.source)};
    if (!k.op.empty()) {
      n.target = fmt::format("{} {}", k.op, k.threshold);
      n.met = Meets(n.value, k.op, k.threshold);
    }
    out.push_back(std::move(n));
  }
  return out;
}

std::vector<std::string> MissingKeyNumbers(const nlohmann::json& summary) {
  std::vector<std::string> out;
  const std::string kind = summary.value("kind", "");
  for (const KeySpec& k : kKeys)
    if (k.kind == kind && !k.optional && !Lookup(summary, k.pointer)) out.emplace_back(k.pointer);
  return out;
}

std::expected<RunReport, std::string> WriteRunReport(const RunReportInput& in) {
  const auto summary_path = in.out_dir / "summary.json";
  auto text = core::ReadTextFile(summary_path, std::size_t{64} << 20);
  if (!text) return std::unexpected(text.error());
  RunReport r;
  r.summary = nlohmann::json::parse(*text, nullptr, false);
  if (r.summary.is_discarded()) return std::unexpected(summary_path.string() + ": not JSON");
  if (in.interrupted) {
    r.summary["interrupted"] = true;
    if (auto ok = core::WriteFileAtomically(summary_path, r.summary.dump(2) + "\n"); !ok)
      return std::unexpected(ok.error());
  }
  if (in.fields != nullptr) {
    const std::string yaml =
        "# The scenario as this run read it: every field, the file's value or the default (# default).\n" +
        scenarios::FieldLogYaml(*in.fields, true);
    if (auto ok = core::WriteFileAtomically(in.out_dir / "resolved_scenario.yaml", yaml); !ok)
      return std::unexpected(ok.error());
  }
  r.numbers = KeyNumbers(r.summary);
  r.goal_met = in.goal_met && std::ranges::none_of(r.numbers, [](const KeyNumber& k) { return k.met == false; });
  if (in.plots) MakePlots(in, r.summary.value("kind", ""), r);
  if (auto ok = core::WriteFileAtomically(in.out_dir / "report.md", ReportMarkdown(r, in)); !ok)
    return std::unexpected(ok.error());
  return r;
}

std::string TerminalSummary(const RunReport& r, const RunReportInput& in) {
  std::string s = fmt::format("{} {}: {}\n", r.summary.value("kind", "?"), r.summary.value("name", ""),
                              in.interrupted ? "INTERRUPTED (partial results)"
                                             : (r.goal_met ? "goal met" : "GOAL NOT MET") +
                                                   (in.goal_rule.empty() ? std::string() : " (" + in.goal_rule + ")"));
  for (const KeyNumber& k : r.numbers) {
    s += fmt::format("  {:<42} {:>12.6g}", k.label, k.value);
    if (k.met) s += fmt::format("   target {} {}", k.target, *k.met ? "ok" : "MISSED");
    s += "\n";
  }
  for (const std::string& note : Notes(r.summary)) s += "  " + note + "\n";
  s += fmt::format("  report: {}/report.md  (all numbers: summary.json)\n", in.out_dir.string());
  return s;
}

}  // namespace homing::app
