#pragma once
// Private to the campaign sources: field paths, run folders, rows and the table.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "homing/scenarios/campaign.hpp"

namespace homing::scenarios::campaign {

// "a.b[2].c" -> {"a", "b", 2, "c"}: map keys and list indices.
struct PathStep {
  std::string key;
  int index = -1;  // >= 0: a list item
};
std::expected<std::vector<PathStep>, std::string> ParseFieldPath(const std::string& path);

inline std::filesystem::path RunDir(const std::filesystem::path& out_dir, int index) {
  return out_dir / "runs" / fmt::format("{:06d}", index);
}

// campaign.json: what merge needs without the campaign file (name, runs, seed, vary
// fields, metrics, success, fingerprint).
nlohmann::json CampaignJson(const CampaignConfig& config);

// A finished run's row from its exit code, draws and summary.json (absent: no metrics).
nlohmann::json MakeRow(const CampaignConfig& config, int index, int exit_code, const CampaignDraw& draw,
                       const std::filesystem::path& run_dir);

// results.csv, summary.json and report.md of the rows (by index) into out_dir.
std::expected<std::filesystem::path, core::Error> WriteTable(const nlohmann::json& campaign,
                                                             const std::map<int, nlohmann::json>& rows,
                                                             const std::filesystem::path& out_dir);

// A JSON file of the campaign's own (campaign.json, row.json, a run's summary.json), if it
// reads and parses.
std::optional<nlohmann::json> ReadJson(const std::filesystem::path& file);

// The rows in a campaign folder (runs/*/row.json), by index.
std::expected<std::map<int, nlohmann::json>, core::Error> ReadRows(const std::filesystem::path& dir);

}  // namespace homing::scenarios::campaign
