// What a run leaves beside its results: the resolved scenario reloads to the
// same scenario, every kind's defaults print as a scenario that parses, every number has a
// range, the check reports every bad field at its own line, report.md and the plots are
// written, the key numbers are read from real summary.json files, and Ctrl-C stops a run
// cleanly (exit 130, partial results marked "interrupted").
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "run_report.hpp"
#include "test_dir.hpp"
#include "text_file.hpp"

namespace hs = homing::scenarios;

namespace {

using homing::testutil::Slurp;
using homing::testutil::Write;

std::vector<std::filesystem::path> ShippedScenarios() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(HOMING_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml" || e.path().string().find("/campaigns/") != std::string::npos) continue;
    out.push_back(e.path());
  }
  return out;
}

// Runs `homing ARGS` with stdout+stderr into log; the child's pid.
pid_t Spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1), ::dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(HOMING_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(HOMING_CLI, argv.data());
    ::_exit(127);
  }
  return pid;
}

int WaitExit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int RunHoming(const std::vector<std::string>& args, const std::filesystem::path& log) {
  return WaitExit(Spawn(args, log));
}

// "  key: 0.25  # default; [0, 1] m": a field whose value is one number.
bool IsNumberLine(const std::string& line) {
  const std::size_t colon = line.find(": ");
  if (colon == std::string::npos) return false;
  std::string value =
      line.substr(colon + 2, line.find("  #") == std::string::npos ? std::string::npos : line.find("  #") - colon - 2);
  if (value.empty()) return false;
  char* end = nullptr;
  std::strtod(value.c_str(), &end);
  return end == value.c_str() + value.size();
}

TEST(ResolvedScenario, EveryShippedScenarioReloadsToTheSameFields) {
  const auto files = ShippedScenarios();
  ASSERT_GE(files.size(), 20u);
  for (const auto& f : files) {
    auto first = hs::LoadScenarioFile(f);
    // A ViSP peer type is registered by the tool (bench/), not in this library's tests.
    if (!first && first.error().message.find("visp_zncc") != std::string::npos) continue;
    ASSERT_TRUE(first) << first.error().ToString();
    const std::string yaml = hs::FieldLogYaml(first->fields, true);
    // The copy sits in the run's folder; its relative paths are still the file's, so it is
    // reloaded as if it stood where the original does.
    auto again = hs::LoadScenarioText(yaml, f);
    ASSERT_TRUE(again) << f << ": " << again.error().ToString() << "\n" << yaml;
    // The same fields and values; only the "# default" marks go (the copy gives every field).
    EXPECT_EQ(hs::FieldLogYaml(again->fields, false), hs::FieldLogYaml(first->fields, false)) << f;
    EXPECT_EQ(again->scenario.kind(), first->scenario.kind()) << f;
    for (const auto& field : again->fields) EXPECT_TRUE(field.given) << f << ": " << field.path << " not written";
  }
}

TEST(PrintDefaults, EveryKindPrintsAScenarioThatParses) {
  const auto kinds = hs::ScenarioKinds();
  ASSERT_GE(kinds.size(), 10u);
  for (const auto& kind : kinds) {
    auto yaml = hs::DefaultsYaml(kind);
    ASSERT_TRUE(yaml) << kind << ": " << yaml.error().ToString();
    EXPECT_NE(yaml->find("kind: \"" + kind + "\""), std::string::npos) << *yaml;
    if (kind.starts_with("rover")) {  // the trackers they default to, with their fields; a rig's R and T
      EXPECT_NE(yaml->find("trackers:\n  - name: "), std::string::npos) << *yaml;
      EXPECT_NE(yaml->find("  - name: \"flown\""), std::string::npos) << *yaml;
      EXPECT_NE(yaml->find("    max_back_match_px: 2"), std::string::npos) << *yaml;
    }
    if (kind == "rover_images") {
      EXPECT_NE(yaml->find("  T: [-0.2, 0, 0]"), std::string::npos) << *yaml;
    }
    if (kind == "sequence" || kind == "rover_images" || kind == "vo_images" || kind == "rover_slopes") {
      // A user's files (or the slopes' terrain list) are needed: the listing marks them.
      EXPECT_NE(yaml->find("# required (e.g. this)"), std::string::npos) << *yaml;
      continue;
    }
    auto parsed = hs::LoadScenarioText(*yaml, "defaults.yaml");
    ASSERT_TRUE(parsed) << kind << ": " << parsed.error().ToString() << "\n" << *yaml;
    auto bare = hs::LoadScenarioText("kind: \"" + kind + "\"\n", "defaults.yaml");
    ASSERT_TRUE(bare);
    EXPECT_EQ(hs::FieldLogYaml(parsed->fields, false), hs::FieldLogYaml(bare->fields, false)) << kind;
  }
}

// "ranges on every number". Every scalar number any kind reads carries its range
// (what --print-defaults prints, what the check enforces), in the defaults and in every
// shipped file (which read the optional blocks the defaults leave out).
TEST(PrintDefaults, EveryNumberHasARange) {
  auto check = [](const hs::FieldLog& log, const std::string& where) {
    int numbers = 0;
    for (const auto& f : log) {
      if (!f.number) continue;
      ++numbers;
      EXPECT_FALSE(f.range.empty()) << where << ": " << f.path << " has no range";
    }
    EXPECT_GT(numbers, 0) << where;
  };
  for (const auto& kind : hs::ScenarioKinds()) {
    auto loaded = hs::LoadScenarioText("kind: \"" + kind + "\"\n", "defaults.yaml");
    if (loaded) check(loaded->fields, kind);  // the file kinds are covered by the shipped files
  }
  // Every kind's listing (the file kinds' too): each scalar number line carries its range.
  for (const auto& kind : hs::ScenarioKinds()) {
    auto yaml = hs::DefaultsYaml(kind);
    ASSERT_TRUE(yaml) << kind;
    std::istringstream lines(*yaml);
    for (std::string line; std::getline(lines, line);)
      if (IsNumberLine(line)) {
        EXPECT_NE(line.find("["), std::string::npos) << kind << ": " << line;
      }
  }
  for (const auto& f : ShippedScenarios()) {
    auto loaded = hs::LoadScenarioFile(f);
    if (!loaded && loaded.error().message.find("visp_zncc") != std::string::npos) continue;  // as above
    ASSERT_TRUE(loaded) << f;
    check(loaded->fields, f.string());
  }
}

TEST(PrintDefaults, CliPrintsAndRejectsAnUnknownKind) {
  homing::testutil::TestDir dir("print_defaults");
  EXPECT_EQ(RunHoming({"run", "--print-defaults", "open_loop"}, dir / "ok.log"), 0);
  EXPECT_NE(Slurp(dir / "ok.log").find("rate_hz:"), std::string::npos) << Slurp(dir / "ok.log");
  EXPECT_EQ(RunHoming({"run", "--print-defaults", "no_such_kind"}, dir / "bad.log"), 3);
  EXPECT_NE(Slurp(dir / "bad.log").find("kind"), std::string::npos) << Slurp(dir / "bad.log");
}

// One error per bad field, each at its own line, and the referenced files checked too.
TEST(ScenarioCheck, ReportsEveryBadFieldAtItsLineAndEveryBadReference) {
  homing::testutil::TestDir dir("scenario_check");
  Write(dir / "bad.cao", "V1\n# 3D Points\n2\nnan 0 0\n1 0 0\n# 3D Lines\n1\n0 1\n0\n0\n0\n");
  Write(dir / "s.yaml",
        "kind: open_loop\n"                        // line 1
        "rate_hz: -4\n"                            // line 2: out of range
        "render:\n"                                // line 3
        "  read_noise_electrons: -8\n"             // line 4: negative noise
        "trajectory: {approach_angle_deg: 1e9}\n"  // line 5: an absurd angle
        "target:\n"                                // line 6
        "  mesh: " HOMING_SOURCE_DIR
        "/models/data/mockup_1_50.obj\n"
        "  models: [{cao: bad.cao, name: far}]\n"  // line 8: a .cao with a NaN
        "camera: missing_camera.xml\n");           // line 9: no such file
  auto checked = hs::CheckScenarioFile(dir / "s.yaml");
  ASSERT_FALSE(checked);
  std::string all;
  for (const auto& e : checked.error()) all += e.ToString() + "\n";
  EXPECT_GE(checked.error().size(), 5u) << all;
  EXPECT_NE(all.find("s.yaml:9:"), std::string::npos) << "the missing camera file, at its line:\n" << all;
  for (const std::string want : {":2:", ":4:", ":5:"}) EXPECT_NE(all.find(want), std::string::npos) << want << all;
  EXPECT_NE(all.find("rate_hz"), std::string::npos) << all;
  EXPECT_NE(all.find("read_noise_electrons"), std::string::npos) << all;
  EXPECT_NE(all.find("approach_angle_deg"), std::string::npos) << all;
  EXPECT_NE(all.find("bad.cao"), std::string::npos) << "the .cao's NaN is found by the check:\n" << all;
  // The CLI prints every one of them and exits 3, before any work.
  EXPECT_EQ(RunHoming({"validate", (dir / "s.yaml").string()}, dir / "v.log"), 3);
  const std::string printed = Slurp(dir / "v.log");
  for (const std::string want : {"s.yaml:2:", "s.yaml:4:", "s.yaml:5:", "bad.cao"})
    EXPECT_NE(printed.find(want), std::string::npos) << want << "\n" << printed;
  EXPECT_EQ(RunHoming({"run", (dir / "s.yaml").string(), "--out", (dir / "out").string()}, dir / "r.log"), 3);
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "summary.json"));
}

TEST(RunProgress, CountsFramesTasksAndTheStopRequest) {
  hs::ResetProgress();
  hs::ExpectTasks(4);
  hs::CountTask();
  hs::CountFrame(), hs::CountFrame();
  const auto p = hs::CurrentProgress();
  EXPECT_EQ(p.tasks_total, 4);
  EXPECT_EQ(p.tasks_done, 1);
  EXPECT_EQ(p.frames_done, 2);
  EXPECT_FALSE(hs::StopRequested());
  hs::RequestStop();
  EXPECT_TRUE(hs::StopRequested());
  hs::ClearStopRequest();
  hs::ResetProgress();
  EXPECT_EQ(hs::CurrentProgress().frames_done, 0);
}

// A small run end to end: report.md with the kind's key numbers against their targets,
// its plot, the resolved scenario (which runs again), and the terminal's short summary.
TEST(RunReport, SmallRunWritesReportPlotAndResolvedScenario) {
  homing::testutil::TestDir dir("run_report");
  Write(dir / "s.yaml", "kind: point_approach\nmonte_carlo_runs: 3\nseed: 5\n");
  ASSERT_EQ(RunHoming({"run", (dir / "s.yaml").string(), "--out", (dir / "out").string()}, dir / "r.log"), 0)
      << Slurp(dir / "r.log");
  const std::string log = Slurp(dir / "r.log"), md = Slurp(dir / "out/report.md");
  EXPECT_NE(log.find("point_approach"), std::string::npos) << log;
  EXPECT_NE(log.find("goal met"), std::string::npos) << log;
  EXPECT_EQ(log.find("\"kind\""), std::string::npos) << "the terminal shows a summary, not the JSON:\n" << log;
  EXPECT_NE(md.find("runs reaching the goal (tracking)"), std::string::npos) << md;
  EXPECT_NE(md.find("| 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("seed 001 Table I"), std::string::npos) << md;
  EXPECT_NE(md.find("![point_approach](point_approach.png)"), std::string::npos) << md;
  EXPECT_GT(std::filesystem::file_size(dir / "out/point_approach.png"), 10000u);
  // The resolved scenario runs again to the same summary.
  ASSERT_EQ(RunHoming({"run", (dir / "out/resolved_scenario.yaml").string(), "--out", (dir / "again").string(),
                       "--quiet", "--no-plots"},
                      dir / "again.log"),
            0)
      << Slurp(dir / "again.log");
  EXPECT_TRUE(Slurp(dir / "again.log").empty()) << "--quiet prints nothing:\n" << Slurp(dir / "again.log");
  auto a = nlohmann::json::parse(Slurp(dir / "out/summary.json")),
       b = nlohmann::json::parse(Slurp(dir / "again/summary.json"));
  EXPECT_EQ(a["tracking"], b["tracking"]);
  EXPECT_EQ(a["improvement_factor"], b["improvement_factor"]);
  EXPECT_FALSE(std::filesystem::exists(dir / "again/point_approach.png"));
  EXPECT_EQ(Slurp(dir / "again/report.md").find("!["), std::string::npos) << "--no-plots embeds no plot";
}

// The report's key numbers are pointers into summary.json: each kind's must resolve in a
// real summary of that kind (a renamed key would silently drop out of the report), here
// from short runs of the kinds that run in seconds.
TEST(RunReport, KeyNumbersResolveInRealSummaries) {
  const std::string kSmallRover =
      "navcam: {width_px: 320, height_px: 240}\npose_estimator: vo\n"
      "motion: {start_distance_m: 4, end_distance_m: 2.3, step_fraction: 0.2}\n";
  homing::testutil::TestDir dir("key_numbers");
  const std::string src = HOMING_SOURCE_DIR;
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"open_loop", "kind: open_loop\nmax_frames: 3\n"},
      {"closed_loop", "kind: closed_loop\nmax_time_s: 0.3\n"},
      {"point_approach", "kind: point_approach\nmonte_carlo_runs: 2\n"},
      {"sequence", Slurp(src + "/scenarios/sequences/mbt_cube.yaml") + "max_frames: 3\n"},
      {"translation_sweep", "kind: translation_sweep\nconfigurations: [C2]\ndistances_m: [0.9]\naxes: [x]\n"},
      // The rover kinds on small navcams, a few stops, VO as the pose estimator (its keys too).
      {"rover", "kind: rover\n" + kSmallRover + "targets: {count: 1}\n"},
      {"rover_slopes", "kind: rover_slopes\n" + kSmallRover + "terrains: [{terrain: flat, trials: 1}]\n"},
      {"rover_drive", "kind: rover_drive\n" + kSmallRover + "drive: {runs: 1, goal_distance_m: 2.5}\n"},
      {"nn_tracker", "kind: nn_tracker\ndrive: {max_frames: 5}\n"},
  };
  for (const auto& [kind, text] : runs) {
    const auto file = dir / (kind + ".yaml"), out = dir / kind;
    Write(file, text);
    RunHoming({"run", file.string(), "--out", out.string(), "--quiet", "--no-plots", "--relative-to",
               src + "/scenarios/sequences"},
              dir / (kind + ".log"));
    ASSERT_TRUE(std::filesystem::exists(out / "summary.json")) << kind << ": " << Slurp(dir / (kind + ".log"));
    const auto summary = nlohmann::json::parse(Slurp(out / "summary.json"));
    EXPECT_EQ(summary["kind"], kind);
    for (const auto& missing : homing::app::MissingKeyNumbers(summary)) ADD_FAILURE() << kind << ": no " << missing;
    EXPECT_GE(homing::app::KeyNumbers(summary).size(), 2u) << kind;
  }
}

// A summary whose key numbers miss a stated target never reads "goal met", whatever the
// kind's own rule said (a closed loop that converged 0.48 m from the dock, say).
TEST(RunReport, AGoalIsNeverMetBesideAMissedTarget) {
  homing::testutil::TestDir dir("goal_guard");
  for (const double final_t_m : {0.0003, 0.48}) {
    Write(dir / "summary.json", nlohmann::json{{"kind", "closed_loop"},
                                               {"name", "t"},
                                               {"frames", 10},
                                               {"loop_ms_per_frame", 1.0},
                                               {"final_error", {{"t_m", final_t_m}, {"r_deg", 0.1}}},
                                               {"joint_limit_violations", 0},
                                               {"false_confident_frames", 0}}
                                    .dump());
    homing::app::RunReportInput in;
    in.out_dir = dir.path(), in.goal_met = true, in.plots = false;
    const auto r = homing::app::WriteRunReport(in);
    ASSERT_TRUE(r) << r.error();
    const bool met = final_t_m < 0.001;
    EXPECT_EQ(r->goal_met, met);
    const std::string terminal = homing::app::TerminalSummary(*r, in);
    EXPECT_NE(terminal.find(met ? "goal met" : "GOAL NOT MET"), std::string::npos) << terminal;
    EXPECT_NE(Slurp(dir / "report.md").find(met ? "Goal: **met**" : "Goal: **not met**"), std::string::npos);
  }
}

// Ctrl-C: the run stops at its next frame, writes what it did (summary.json marked
// interrupted, report.md saying so) and exits 130.
TEST(RunInterrupt, SigintStopsCleanlyWithPartialResults) {
  homing::testutil::TestDir dir("run_interrupt");
  const std::string scenario = std::string(HOMING_SOURCE_DIR) + "/scenarios/rendezvous/nominal.yaml";
  const pid_t pid = Spawn({"run", scenario, "--out", (dir / "out").string(), "--no-plots"}, dir / "r.log");
  std::this_thread::sleep_for(std::chrono::seconds(6));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  ASSERT_EQ(WaitExit(pid), 130) << Slurp(dir / "r.log");
  const auto summary = nlohmann::json::parse(Slurp(dir / "out/summary.json"));
  EXPECT_EQ(summary["interrupted"], true);
  EXPECT_LT(summary["frames"].get<int>(), 1804) << "the run went on to its end";
  EXPECT_NE(Slurp(dir / "out/report.md").find("Interrupted"), std::string::npos);
  EXPECT_NE(Slurp(dir / "r.log").find("INTERRUPTED"), std::string::npos) << Slurp(dir / "r.log");
  for (const auto& e : std::filesystem::directory_iterator(dir / "out"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left a temporary file";
}

}  // namespace

namespace {

// A many-run kind stopped by Ctrl-C keeps its whole drives only: a drive cut short by the
// stop is dropped, not scored as one that missed its goal.
TEST(RunInterrupt, ManyRunKindKeepsOnlyWholeDrives) {
  homing::testutil::TestDir dir("run_interrupt_drives");
  Write(dir / "s.yaml",
        "kind: rover_drive\nnavcam: {width_px: 320, height_px: 240}\nmotion: {start_distance_m: 4}\n"
        "drive: {runs: 40, goal_distance_m: 2.5}\n");
  const pid_t pid =
      Spawn({"run", (dir / "s.yaml").string(), "--out", (dir / "out").string(), "--no-plots"}, dir / "r.log");
  std::this_thread::sleep_for(std::chrono::seconds(4));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  ASSERT_EQ(WaitExit(pid), 130) << Slurp(dir / "r.log");
  const auto summary = nlohmann::json::parse(Slurp(dir / "out/summary.json"));
  EXPECT_EQ(summary["interrupted"], true);
  int kept = 0;
  for (const auto& row : summary["table"]) {
    if (row["tracker"] != "flown") continue;
    kept = row["runs"].get<int>();
    EXPECT_EQ(row["reached_goal"], row["runs"]) << "a drive cut short was scored: " << row.dump();
  }
  EXPECT_LT(kept, 40) << "the campaign went on to its end";
}

}  // namespace
