#pragma once
// Monte Carlo campaigns over any scenario kind (`homing campaign FILE --out DIR`). A
// campaign file names a base scenario, a number of runs and the fields to vary; run i's
// scenario is the base with those fields drawn from their distributions by a generator
// seeded from (seed, i) alone, so a run is the same whichever machine, shard or job runs
// it. Each run is its own `homing run` process (runs/NNNNNN/: scenario.yaml, its outputs,
// log.txt, row.json), so a crash stays in its run and a killed campaign leaves only whole
// runs: a run is finished when its row.json exists (written atomically after the run's
// process exits), a rerun skips those and redoes the rest, and the table is rebuilt from
// the rows in index order, never appended to. `--shard K/N` runs the indices i with
// i % N == K - 1; `homing merge` combines shard folders into the one table.
//
//   campaign: nominal_random            # its name
//   scenario: ../rendezvous/nominal.yaml
//   runs: 200
//   seed: 1                             # the base's top-level `seed` becomes seed + i
//   set: {max_frames: 60}               # fixed overrides (dotted paths, [k] for list items)
//   vary:
//     - {field: initial_error.translation_pct, uniform: [0.5, 2.0]}
//     - {field: lighting[0].sun_irradiance, normal: [1.0, 0.1]}      # mean, sigma
//     - {field: render.read_noise_electrons, choice: [4, 8, 16]}
//     - {field: initial_error.seed, index: true}                     # the run's index
//   metrics: {z_pct_max: error.z_pct.max, tracked: tracked_frames}  # summary.json paths
//   success: [{metric: z_pct_max, max: 0.5}]   # and the run's own goal (exit 0)
#include <cstdint>
#include <expected>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"

namespace homing::scenarios {

struct CampaignVary {
  enum class Law { kUniform, kNormal, kChoice, kIndex };
  std::string field;  // dotted path into the scenario, [k] for list items
  Law law = Law::kUniform;
  double a = 0.0, b = 0.0;          // uniform: [a, b]; normal: mean a, sigma b; index: first a
  std::vector<YAML::Node> choices;  // choice: one of them, equally likely
};

struct CampaignMetric {
  std::string name, path;  // a column, and its dotted path into the run's summary.json
};

struct CampaignSuccess {
  std::string metric;
  std::optional<double> min, max;
};

struct CampaignConfig {
  std::filesystem::path file;  // the campaign file
  std::string name;
  std::filesystem::path scenario;  // the base scenario (resolved against the campaign's folder)
  YAML::Node base;                 // its parsed text
  int runs = 0;
  std::uint64_t seed = 1;
  std::vector<std::pair<std::string, YAML::Node>> set;
  std::vector<CampaignVary> vary;
  std::vector<CampaignMetric> metrics;  // empty: every number in summary.json outside lists
  std::vector<CampaignSuccess> success;
  std::string fingerprint;  // of the campaign and base texts: shards of one campaign match
};

// Reads and checks a campaign file, its base scenario and run 0's generated scenario.
std::expected<CampaignConfig, core::InputError> LoadCampaign(const std::filesystem::path& file);

// Run i's scenario (YAML text) and the values drawn for it (field -> value, in vary order).
struct CampaignDraw {
  std::string scenario_yaml;
  std::vector<std::pair<std::string, std::string>> values;
};
std::expected<CampaignDraw, std::string> DrawRun(const CampaignConfig& config, int index);

struct CampaignOptions {
  int jobs = 1;                      // runs at once (processes)
  int threads_per_run = 0;           // each run's threads (0: the cores / jobs)
  int shard = 1, shards = 1;         // --shard K/N
  std::filesystem::path homing_exe;  // the binary that runs each scenario
  bool quiet = false;
};

struct CampaignResult {
  int finished = 0, skipped = 0, failed = 0;  // this invocation's runs
  bool interrupted = false;
  std::filesystem::path table;  // results.csv (empty for a shard: `homing merge` writes it)
};

// Runs (or resumes) a campaign into out_dir. SIGINT / SIGTERM stop it cleanly: running
// runs are killed and redone by the next invocation.
std::expected<CampaignResult, core::Error> RunCampaign(const CampaignConfig& config,
                                                       const std::filesystem::path& out_dir,
                                                       const CampaignOptions& options);

// Combines the runs of campaign folders (shards, or one folder) into out_dir's
// results.csv, summary.json and report.md. Every folder must hold the same campaign.
std::expected<std::filesystem::path, core::Error> MergeCampaign(const std::vector<std::filesystem::path>& dirs,
                                                                const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
