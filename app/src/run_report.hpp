#pragma once
// What every `homing run` leaves beside its results: the resolved scenario (every field,
// the file's value or the default), the kind's plots (PNG, by its matplotlib script), and
// report.md (the key numbers against their targets, the plots embedded, the files); and
// the short summary the terminal shows (the full JSON stays in summary.json).
#include <expected>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "homing/scenarios/yaml_fields.hpp"

namespace homing::app {

// One key number of a run: its value from summary.json and, where the literature or an
// issue sets one, its target ("<= 0.5", from "seed 004").
struct KeyNumber {
  std::string label;
  double value = 0.0;
  std::string target;       // "" when the number has none
  std::optional<bool> met;  // whether the value meets the target
  std::string source;
};

std::vector<KeyNumber> KeyNumbers(const nlohmann::json& summary);
// The key-number pointers of the summary's kind that it does not hold (a renamed key).
std::vector<std::string> MissingKeyNumbers(const nlohmann::json& summary);

struct RunReportInput {
  std::filesystem::path out_dir;
  const scenarios::FieldLog* fields = nullptr;  // the parse's log (nullptr: no resolved scenario)
  bool goal_met = false;
  bool interrupted = false;
  bool plots = true;
  std::filesystem::path scripts_dir;  // the plot scripts (scripts/ of the source tree)
  std::vector<std::string> files;     // the kind's outputs, for the report's list
  std::string goal_rule;              // what the goal checked (the kind's rule)
};

struct RunReport {
  nlohmann::json summary;
  std::vector<KeyNumber> numbers;
  std::vector<std::filesystem::path> plots;
  std::string plot_note;  // why a plot is missing ("" when all were made)
  // The kind's goal, and no key number that states a target missed it: a summary that
  // prints a target MISSED never says "goal met", whatever the kind's own rule checked.
  bool goal_met = false;
};

// Writes resolved_scenario.yaml, the plots and report.md into out_dir (summary.json is
// there already; an interrupted run's gains "interrupted": true). Atomic files.
std::expected<RunReport, std::string> WriteRunReport(const RunReportInput& in);

// A few lines for the terminal: kind and name, the key numbers against their targets, the goal.
std::string TerminalSummary(const RunReport& report, const RunReportInput& in);

}  // namespace homing::app
