// `homing`: the command-line tool. run / validate / bench.
#include <fmt/format.h>

#include <malloc.h>
#include <oneapi/tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gallery.hpp"
#include "homing/bench/closedloop_bench.hpp"
#include "homing/bench/edge_bench.hpp"  // declared always; built with HOMING_WITH_VISP
#include "homing/bench/mesh_bench.hpp"
#include "homing/bench/rbf_bench.hpp"
#include "homing/bench/render_bench.hpp"
#include "homing/bench/start_check_bench.hpp"
#include "homing/bench/visp_peers.hpp"  // declared always; built with HOMING_WITH_VISP
#include "homing/bench/vo_bench.hpp"
#include "homing/bench/vtt_bench.hpp"
#include "homing/scenarios/campaign.hpp"
#include "homing/scenarios/exit_codes.hpp"
#include "homing/scenarios/kind.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "model_export.hpp"
#include "progress_line.hpp"
#include "run_report.hpp"
#include "validate_file.hpp"

#ifndef HOMING_VERSION
#define HOMING_VERSION "unknown"
#endif
#ifndef HOMING_SCRIPTS_DIR
#define HOMING_SCRIPTS_DIR "scripts"
#endif

namespace hs = homing::scenarios;

namespace {

// An error on stderr, with its kind unless it is bad input (whose message names the file),
// and its exit code from the one map (exit_codes.hpp).
int Fail(const homing::core::Error& e) {
  if (e.kind == homing::core::ErrorKind::kBadInput) {
    // file:line:column: field: message, as compilers print (or the message alone).
    fmt::print(stderr, "{}{}\n", e.where.file.empty() ? "homing: " : "", e.ToString());
  } else {
    fmt::print(stderr, "homing: {}: {}\n", homing::core::ToString(e.kind), e.ToString());
  }
  return hs::ExitCodeFor(e.kind);
}

// What a kind's run left: the error that stopped it (no outputs then), or its goal and files.
struct RunOutcome {
  std::optional<int> failed;  // an exit code: nothing was written
  hs::KindOutcome outcome;
};

RunOutcome RunScenario(const hs::Scenario& scenario, const std::string& out_dir, bool video) {
  auto outcome = hs::RunKind(scenario, {out_dir, video});
  if (!outcome) return {Fail(outcome.error()), {}};
  return {std::nullopt, std::move(*outcome)};
}

struct RunArgs {
  std::string file, out_dir = "out/default", relative_to, print_defaults;
  bool video = false, quiet = false, no_plots = false;
};

// A run end to end: the scenario (or the built-in default) with its resolved fields, the
// progress line, Ctrl-C as a clean stop, the kind's outputs, then the report files and
// the terminal's short summary.
int RunCommand(const RunArgs& a) {
  if (!a.print_defaults.empty()) {
    auto yaml = hs::DefaultsYaml(a.print_defaults);
    if (!yaml) return Fail(homing::core::Error::BadInput(yaml.error()));
    fmt::print("# homing run --print-defaults {}: every field this kind reads, its default and range\n{}",
               a.print_defaults, *yaml);
    return hs::kExitOk;
  }
  hs::LoadedScenario loaded = hs::DefaultLoadedScenario();
  if (!a.file.empty()) {
    auto file = hs::CheckScenarioFile(a.file, a.relative_to);  // every problem, before any work
    if (!file) {
      int rc = hs::kExitBadInput;
      for (const auto& e : file.error()) rc = Fail(homing::core::Error::BadInput(e));
      return rc;
    }
    loaded = std::move(*file);
  }
  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) return Fail(homing::core::Error::Io(fmt::format("cannot create {}: {}", a.out_dir, ec.message())));
  homing::app::StopOnSignals();
  RunOutcome outcome;
  {
    const homing::app::ProgressLine progress(!a.quiet);
    outcome = RunScenario(loaded.scenario, a.out_dir, a.video);
  }
  if (outcome.failed) return *outcome.failed;
  const char* scripts = std::getenv("HOMING_SCRIPTS");
  homing::app::RunReportInput in{a.out_dir,
                                 &loaded.fields,
                                 outcome.outcome.goal.met,
                                 hs::StopRequested(),
                                 !a.no_plots,
                                 scripts != nullptr ? scripts : HOMING_SCRIPTS_DIR,
                                 outcome.outcome.files,
                                 outcome.outcome.goal.rule};
  auto report = homing::app::WriteRunReport(in);
  if (!report) return Fail(homing::core::Error::Io(report.error()));
  if (!a.quiet) fmt::print("{}", homing::app::TerminalSummary(*report, in));
  if (in.interrupted) return hs::kExitInterrupted;
  return report->goal_met ? hs::kExitOk : hs::kExitGoalNotMet;
}

// Every file is checked (one bad file does not stop the others); exit 3 if any is bad.
int ValidateFiles(const std::vector<std::string>& files) {
  int rc = hs::kExitOk;
  for (const auto& f : files) {
    if (auto what = homing::app::ValidateFile(f); !what) {
      for (const auto& e : what.error()) rc = Fail(homing::core::Error::BadInput(e));
    } else {
      fmt::print("{}: ok: {}\n", f, *what);
    }
  }
  return rc;
}

struct CampaignArgs {
  std::string file, out_dir = "out/campaign", shard = "1/1";
  int jobs = 1, threads_per_run = 0;
  bool quiet = false;
};

int RunCampaignCommand(const CampaignArgs& a) {
  hs::CampaignOptions o;
  o.jobs = a.jobs, o.threads_per_run = a.threads_per_run, o.quiet = a.quiet;
  if (std::sscanf(a.shard.c_str(), "%d/%d", &o.shard, &o.shards) != 2 || o.shards < 1 || o.shard < 1 ||
      o.shard > o.shards) {
    fmt::print(stderr, "homing: --shard must be K/N with 1 <= K <= N (got '{}')\n", a.shard.substr(0, 40));
    return hs::kExitUsage;
  }
  // Each run execs this very binary (the child's /proc/self/exe is its parent's image),
  // so a rebuild while the campaign runs cannot mix versions into one table.
  o.homing_exe = "/proc/self/exe";
  auto config = hs::LoadCampaign(a.file);
  if (!config) return Fail(homing::core::Error::BadInput(config.error()));
  auto result = hs::RunCampaign(*config, a.out_dir, o);
  if (!result) return Fail(result.error());
  fmt::print("campaign {}: {} runs finished now, {} already done, {} not succeeded{}\n", config->name, result->finished,
             result->skipped, result->failed, result->interrupted ? ", interrupted" : "");
  if (!result->table.empty()) fmt::print("wrote {} (summary.json, report.md beside it)\n", result->table.string());
  if (result->interrupted) {
    fmt::print(stderr, "homing: campaign interrupted: run the same command again to finish it\n");
    return hs::kExitGoalNotMet;
  }
  return hs::kExitOk;
}

// A frame loop frees and allocates the same image buffers every frame. glibc maps a large
// buffer afresh and unmaps it on free (its threshold adapts only slowly), so every new
// buffer is a run of page faults, which on a virtual machine cost more than the frame's
// work; kept in the heap instead, a frame reuses the last one's memory, and the first frame
// the warm-up's (the latency targets are of the tracker, not of the kernel).
void KeepFreedMemory() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);  // larger blocks (a 10^6-triangle mesh's) still mapped
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

// A benchmark's bench.json is on disk; its text goes to stdout.
int RunBench(const std::string& name, const std::string& out_dir, const homing::bench::EdgeBenchOptions& edge,
             const homing::bench::StartCheckBenchOptions& start, const homing::bench::MeshBenchOptions& mesh) {
  auto report = [](const std::expected<std::string, homing::core::Error>& result) {
    if (!result) return Fail(result.error());
    fmt::print("{}", *result);
    return int{hs::kExitOk};
  };
  if (name == "render") return report(homing::bench::RunRenderBench(out_dir));
  if (name == "closedloop") return report(homing::bench::RunClosedLoopBench(out_dir));
  if (name == "vtt") return report(homing::bench::RunVttBench(out_dir));
  if (name == "vo") return report(homing::bench::RunVoBench(out_dir));
  if (name == "rbf") return report(homing::bench::RunRbfBench(out_dir));
  if (name == "startcheck") return report(homing::bench::RunStartCheckBench(out_dir, start));
  if (name == "mesh") return report(homing::bench::RunMeshBench(out_dir, mesh));
#ifdef HOMING_HAVE_EDGE_BENCH
  if (name == "edge") return report(homing::bench::RunEdgeBench(out_dir, edge));
  constexpr const char* kAvailable = "render, closedloop, vtt, vo, rbf, startcheck, mesh, edge";
#else
  (void)edge;  // edge needs the ViSP peer (HOMING_WITH_VISP)
  constexpr const char* kAvailable = "render, closedloop, vtt, vo, rbf, startcheck, mesh";
#endif
  fmt::print(stderr, "homing: benchmark '{}' is not available in this build (available: {})\n", name, kAvailable);
  return hs::kExitUsage;
}

// Every subcommand's options, filled by CLI11.
struct CliArgs {
  RunArgs run;
  int threads = 0;
  CampaignArgs campaign;
  std::vector<std::string> merge_dirs;
  std::string merge_out = "out/campaign";
  std::vector<std::string> validate_files;
  std::string bench_name, bench_out = "out/bench";
  homing::bench::EdgeBenchOptions edge{};
  homing::bench::StartCheckBenchOptions start{};
  homing::bench::MeshBenchOptions mesh{};
  std::string gallery_out = "docs/gallery", models_out = "models/data";
  std::optional<std::uint64_t> generate_satellite;
};

struct Subcommands {
  CLI::App *run, *campaign, *merge, *validate, *bench, *gallery, *models;
};

CLI::App* AddRun(CLI::App& app, CliArgs& a) {
  CLI::App* run = app.add_subcommand(
      "run", "Run a scenario file (or the built-in default): DIR/summary.json, the kind's tables, report.md, plots");
  run->add_option("file", a.run.file, "Scenario YAML (default: the built-in default scenario)");
  run->add_option("--out", a.run.out_dir, "Output directory")->capture_default_str();
  run->add_flag("--video", a.run.video, "Also write DIR/overlay.mp4: the tracked model drawn on every frame");
  run->add_option("--relative-to", a.run.relative_to,
                  "Resolve the scenario's relative paths from this folder (a campaign's generated scenarios)");
  run->add_flag("--quiet", a.run.quiet, "No progress line and no summary (the files are written as always)");
  run->add_flag("--no-plots", a.run.no_plots, "Skip the PNG plots (report.md says so)");
  run->add_option("--print-defaults", a.run.print_defaults,
                  "Print KIND's fields with their defaults and ranges as YAML, and exit");
  return run;
}

CLI::App* AddCampaign(CLI::App& app, CliArgs& a) {
  CLI::App* campaign = app.add_subcommand(
      "campaign", "Run (or resume) a Monte Carlo campaign: DIR/results.csv, summary.json, report.md");
  campaign->add_option("file", a.campaign.file, "Campaign YAML")->required();
  campaign->add_option("--out", a.campaign.out_dir, "Output directory")->capture_default_str();
  campaign->add_option("--jobs", a.campaign.jobs, "Runs at once")->capture_default_str()->check(CLI::Range(1, 256));
  campaign->add_option("--threads-per-run", a.campaign.threads_per_run, "Each run's threads (0: the cores / jobs)")
      ->check(CLI::Range(0, 1024));
  campaign->add_option("--shard", a.campaign.shard, "Run only shard K of N (i % N == K - 1), e.g. 2/4")
      ->capture_default_str();
  campaign->add_flag("--quiet", a.campaign.quiet, "No progress lines");
  return campaign;
}

CLI::App* AddBench(CLI::App& app, CliArgs& a) {
  CLI::App* bench = app.add_subcommand("bench", "Run a benchmark against its peer, write DIR/bench.json");
  bench->add_option("name", a.bench_name, "render | edge | closedloop | vtt | vo | rbf | startcheck | mesh")
      ->required();
  bench->add_option("--out", a.bench_out, "Output directory")->capture_default_str();
  bench
      ->add_option("--visp-threshold,--peer-threshold", a.edge.peer_me_threshold,
                   "edge: the tuned ViSP peer's vpMe likelihood threshold")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e7));
  bench->add_option("--visp-mask-size", a.edge.peer_mask_size, "edge: the tuned ViSP peer's vpMe mask size (odd)")
      ->capture_default_str()
      ->check(CLI::Range(3, 15));
  bench->add_option("--visp-scanline", a.edge.peer_scanline, "edge: the tuned ViSP peer's scan-line visibility")
      ->capture_default_str();
  bench->add_option("--frames", a.edge.max_frames, "edge: at most this many frames (0: the whole approach)");
  bench->add_option("--stride", a.edge.stride, "edge: every n-th frame of the approach (larger motion per frame)");
  bench
      ->add_option("--first-seed", a.start.first_seed,
                   "startcheck: the first generated satellite (1000 on: test split)")
      ->capture_default_str();
  bench->add_option("--satellites", a.start.satellites, "startcheck: how many satellites")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  bench->add_option("--wrong-per-view", a.start.wrong_per_view, "startcheck: starts 5-20 % / 5-30 deg off per view")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  bench->add_option("--near-per-view", a.start.near_per_view, "startcheck: starts 2 % / 3 deg off per view")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  bench->add_flag("--realistic-lens", a.start.realistic_lens,
                  "startcheck: render through realistic.yaml's lens and blur (no calibration error)");
  bench->add_option("--boxes", a.mesh.boxes, "mesh: the detail's boxes, 12 triangles each")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  return bench;
}

Subcommands AddSubcommands(CLI::App& app, CliArgs& a) {
  Subcommands s{};
  s.run = AddRun(app, a);
  app.add_option("--threads", a.threads, "Threads for the job (0: all cores)")->check(CLI::Range(0, 1024));
  s.campaign = AddCampaign(app, a);
  s.merge = app.add_subcommand("merge", "Combine campaign shard folders into one table");
  s.merge->add_option("dirs", a.merge_dirs, "Campaign folders (each with campaign.json and runs/)")->required();
  s.merge->add_option("--out", a.merge_out, "Output directory")->capture_default_str();
  s.validate = app.add_subcommand(
      "validate", "Check input files (scenarios, campaigns, .cao, cameras, poses) without running them");
  s.validate
      ->add_option("files", a.validate_files, "Scenario, campaign, .cao, camera (.yaml .xml .cahvor ...) or pose files")
      ->required();
  s.bench = AddBench(app, a);
  s.gallery = app.add_subcommand("gallery", "Render the satellite mock-up gallery (far, mid, near, low light) as PNG");
  s.gallery->add_option("--out", a.gallery_out, "Output directory")->capture_default_str();
  s.models = app.add_subcommand("models", "Write the mock-up mesh (OBJ+MTL) and its .cao line models");
  s.models->add_option("--out", a.models_out, "Output directory")->capture_default_str();
  s.models->add_option(
      "--generate-satellite", a.generate_satellite,
      "Write only the generated satellite of this seed (OBJ+MTL; seeds from 1000 on are the test split)");
  return s;
}

// The parsed command, run.
int Dispatch(const Subcommands& s, const CliArgs& a) {
  if (*s.validate) return ValidateFiles(a.validate_files);
  if (*s.campaign) return RunCampaignCommand(a.campaign);
  if (*s.merge) {
    std::vector<std::filesystem::path> dirs(a.merge_dirs.begin(), a.merge_dirs.end());
    auto table = hs::MergeCampaign(dirs, a.merge_out);
    if (!table) return Fail(table.error());
    fmt::print("wrote {} (summary.json, report.md beside it)\n", table->string());
    return hs::kExitOk;
  }
  if (*s.bench) return RunBench(a.bench_name, a.bench_out, a.edge, a.start, a.mesh);
  // Commands that write files: list them, or say why they could not be written.
  auto report = [](const std::expected<std::vector<std::filesystem::path>, std::string>& written) {
    if (!written) return Fail(homing::core::Error::Io(written.error()));
    for (const auto& f : *written) fmt::print("{}\n", f.string());
    return int{hs::kExitOk};
  };
  if (*s.models && a.generate_satellite)
    return report(homing::app::ExportGeneratedSatellite(*a.generate_satellite, a.models_out));
  if (*s.models) return report(homing::app::ExportModels(a.models_out));
  if (*s.gallery) return report(homing::app::WriteGallery(a.gallery_out));
  // `homing` alone and `homing run` without a file both run the built-in default.
  return RunCommand(a.run);
}

}  // namespace

int main(int argc, char** argv) {
#ifdef HOMING_HAVE_EDGE_BENCH
  homing::bench::RegisterVispRoverPeers();  // ViSP's template tracker as a rover peer type
#endif
  CLI::App app{"homing: vision navigation and visual servoing for targeted approaches"};
  app.set_version_flag("--version", std::string("homing ") + HOMING_VERSION);
  app.require_subcommand(0, 1);
  app.footer(
      "Exit codes: 0 ok, 1 goal not met (outputs written) or unreachable, 2 usage, 3 bad input file, 4 output not "
      "written, 5 internal error.");
  CliArgs args;
  const Subcommands commands = AddSubcommands(app, args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return hs::kExitUsage;
  }
  for (const std::string* out : {&args.run.out_dir, &args.bench_out, &args.campaign.out_dir, &args.merge_out})
    if (out->empty()) {
      fmt::print(stderr, "homing: --out must name a folder (got an empty string)\n");
      return hs::kExitUsage;
    }
  KeepFreedMemory();
  std::unique_ptr<tbb::global_control> thread_limit;
  if (args.threads > 0) {
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);
    cv::setNumThreads(args.threads);
  }
  try {
    return Dispatch(commands, args);
  } catch (const std::exception& e) {
    return Fail(homing::core::Error::Internal(e.what()));
  }
}
