// A campaign's rows and its table: results.csv (one row per finished run, by index),
// summary.json (success rate, each metric's percentiles) and report.md. Built from the
// rows alone, so the same rows give the same bytes however they were run or sharded.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "campaign_internal.hpp"
#include "homing/core/atomic_file.hpp"
#include "homing/core/percentile.hpp"

namespace homing::scenarios::campaign {
namespace {

std::string StatusOf(int exit_code) {
  switch (exit_code) {
    case 0:
      return "ok";
    case 1:
      return "goal_not_met";
    case 3:
      return "bad_input";
    case 4:
      return "output_not_written";
    case 5:
      return "internal_error";
    default:
      return exit_code >= 128 ? fmt::format("crashed_signal_{}", exit_code - 128) : fmt::format("exit_{}", exit_code);
  }
}

// The number at a dotted path of summary.json (bools as 0 / 1), if there is one.
std::optional<double> At(const nlohmann::json& j, const std::string& path) {
  auto steps = ParseFieldPath(path);
  if (!steps) return std::nullopt;
  const nlohmann::json* n = &j;
  for (const PathStep& s : *steps) {
    if (s.index >= 0) {
      if (!n->is_array() || s.index >= static_cast<int>(n->size())) return std::nullopt;
      n = &(*n)[s.index];
    } else {
      if (!n->is_object() || !n->contains(s.key)) return std::nullopt;
      n = &(*n)[s.key];
    }
  }
  if (n->is_boolean()) return n->get<bool>() ? 1.0 : 0.0;
  if (n->is_number()) return n->get<double>();
  return std::nullopt;
}

// Every number of summary.json outside lists, by dotted path (the default metrics).
void Flatten(const nlohmann::json& j, const std::string& prefix, nlohmann::json& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    std::string name = prefix;
    if (!name.empty()) name += '.';
    name += it.key();
    if (it->is_object())
      Flatten(*it, name, out);
    else if (it->is_boolean())
      out[name] = it->get<bool>() ? 1.0 : 0.0;
    else if (it->is_number())
      out[name] = it->get<double>();
  }
}

}  // namespace

std::optional<nlohmann::json> ReadJson(const std::filesystem::path& file) {
  auto text = core::ReadTextFile(file);  // the bounded reader every input goes through
  if (!text) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

nlohmann::json CampaignJson(const CampaignConfig& c) {
  nlohmann::json j{{"campaign", c.name}, {"runs", c.runs}, {"seed", c.seed}, {"fingerprint", c.fingerprint}};
  j["vary"] = nlohmann::json::array();
  for (const auto& v : c.vary) j["vary"].push_back(v.field);
  j["metrics"] = nlohmann::json::array();
  for (const auto& m : c.metrics) j["metrics"].push_back({{"name", m.name}, {"path", m.path}});
  j["success"] = nlohmann::json::array();
  for (const auto& s : c.success) {
    nlohmann::json e{{"metric", s.metric}};
    if (s.min) e["min"] = *s.min;
    if (s.max) e["max"] = *s.max;
    j["success"].push_back(e);
  }
  return j;
}

nlohmann::json MakeRow(const CampaignConfig& c, int index, int exit_code, const CampaignDraw& draw,
                       const std::filesystem::path& run_dir) {
  nlohmann::json row{{"index", index}, {"exit_code", exit_code}, {"status", StatusOf(exit_code)}};
  row["values"] = nlohmann::json::object();
  for (const auto& [field, value] : draw.values) row["values"][field] = value;
  nlohmann::json metrics = nlohmann::json::object();
  if (const auto summary = ReadJson(run_dir / "summary.json"); summary && summary->is_object()) {
    if (c.metrics.empty()) Flatten(*summary, "", metrics);
    for (const auto& m : c.metrics) {
      const auto v = At(*summary, m.path);
      metrics[m.name] = v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
    }
  }
  row["metrics"] = metrics;
  bool success = exit_code == 0;
  for (const auto& s : c.success) {
    const auto& v = metrics.contains(s.metric) ? metrics[s.metric] : nlohmann::json(nullptr);
    if (!v.is_number() || (s.min && v.get<double>() < *s.min) || (s.max && v.get<double>() > *s.max)) success = false;
  }
  row["success"] = success;
  return row;
}

namespace {

std::string Cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q(1, '"');
  for (char c : s) {
    q += c;
    if (c == '"') q += c;
  }
  q += '"';
  return q;
}

std::string Number(const nlohmann::json& v) { return v.is_number() ? fmt::format("{}", v.get<double>()) : ""; }

std::vector<std::string> MetricColumns(const nlohmann::json& campaign, const std::map<int, nlohmann::json>& rows) {
  std::vector<std::string> names;
  for (const auto& m : campaign["metrics"]) names.push_back(m["name"].get<std::string>());
  if (!names.empty()) return names;
  std::set<std::string> all;  // the default: every number any run's summary has, sorted
  for (const auto& [i, row] : rows)
    for (auto it = row["metrics"].begin(); it != row["metrics"].end(); ++it) all.insert(it.key());
  return {all.begin(), all.end()};
}

double Percentile(const std::vector<double>& sorted, double p) { return core::NearestRankPercentile(sorted, p); }

nlohmann::json MetricStats(const std::map<int, nlohmann::json>& rows, const std::string& name) {
  std::vector<double> v;
  for (const auto& [i, row] : rows)
    if (row["metrics"].contains(name) && row["metrics"][name].is_number()) v.push_back(row["metrics"][name]);
  if (v.empty()) return {{"n", 0}};
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  return {{"n", v.size()},
          {"sum", sum},
          {"mean", sum / v.size()},
          {"min", v.front()},
          {"p5", Percentile(v, 5)},
          {"p50", Percentile(v, 50)},
          {"p95", Percentile(v, 95)},
          {"max", v.back()}};
}

std::string Csv(const nlohmann::json& campaign, const std::map<int, nlohmann::json>& rows,
                const std::vector<std::string>& metrics) {
  std::string out = "index,status,exit_code,success";
  for (const auto& f : campaign["vary"]) out += ',', out += Cell(f.get<std::string>());
  for (const auto& m : metrics) out += ',', out += Cell(m);
  out += "\n";
  for (const auto& [i, row] : rows) {
    out += fmt::format("{},{},{},{}", i, Cell(row["status"].get<std::string>()), row["exit_code"].get<int>(),
                       row["success"].get<bool>() ? 1 : 0);
    for (const auto& f : campaign["vary"]) {
      const std::string key = f.get<std::string>();
      out += ',', out += Cell(row["values"].contains(key) ? row["values"][key].get<std::string>() : "");
    }
    for (const auto& m : metrics) out += ',', out += (row["metrics"].contains(m) ? Number(row["metrics"][m]) : "");
    out += "\n";
  }
  return out;
}

std::string Report(const nlohmann::json& summary, const std::map<int, nlohmann::json>& rows) {
  std::string md = fmt::format("# Campaign `{}`\n\n", summary["campaign"].get<std::string>());
  md += fmt::format("{} of {} runs finished; {} succeeded (the run's own goal{}): **{:.1f} %** of the finished.\n\n",
                    summary["finished"].get<int>(), summary["runs"].get<int>(), summary["succeeded"].get<int>(),
                    summary["success_conditions"].empty() ? "" : " and the campaign's success conditions",
                    100.0 * summary["success_rate"].get<double>());
  md += "| metric | n | sum | mean | min | p5 | p50 | p95 | max |\n|---|---|---|---|---|---|---|---|---|\n";
  for (auto it = summary["metrics"].begin(); it != summary["metrics"].end(); ++it) {
    const auto& s = *it;
    if (s["n"].get<int>() == 0) continue;
    md += fmt::format("| {} | {} | {:.6g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} |\n", it.key(),
                      s["n"].get<int>(), s["sum"].get<double>(), s["mean"].get<double>(), s["min"].get<double>(),
                      s["p5"].get<double>(), s["p50"].get<double>(), s["p95"].get<double>(), s["max"].get<double>());
  }
  std::string failed;
  int shown = 0;
  for (const auto& [i, row] : rows)
    if (!row["success"].get<bool>() && shown++ < 20)
      failed += fmt::format("- run {}: {}\n", i, row["status"].get<std::string>());
  if (!failed.empty()) md += "\nRuns that did not succeed (the first 20):\n\n" + failed;
  md += "\nEach run's scenario, outputs and log: `runs/NNNNNN/`; every row: `results.csv`.\n";
  return md;
}

}  // namespace

std::expected<std::filesystem::path, core::Error> WriteTable(const nlohmann::json& campaign,
                                                             const std::map<int, nlohmann::json>& rows,
                                                             const std::filesystem::path& out_dir) {
  const auto metrics = MetricColumns(campaign, rows);
  nlohmann::json summary{{"campaign", campaign["campaign"]},
                         {"runs", campaign["runs"]},
                         {"fingerprint", campaign["fingerprint"]},
                         {"finished", rows.size()},
                         {"success_conditions", campaign["success"]}};
  int succeeded = 0;
  nlohmann::json statuses = nlohmann::json::object();
  for (const auto& [i, row] : rows) {
    succeeded += row["success"].get<bool>();
    statuses[row["status"].get<std::string>()] = statuses.value(row["status"].get<std::string>(), 0) + 1;
  }
  summary["succeeded"] = succeeded, summary["statuses"] = statuses;
  summary["success_rate"] = rows.empty() ? 0.0 : static_cast<double>(succeeded) / rows.size();
  summary["metrics"] = nlohmann::json::object();
  for (const auto& m : metrics) summary["metrics"][m] = MetricStats(rows, m);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  const std::vector<std::pair<std::string, std::string>> files{{"results.csv", Csv(campaign, rows, metrics)},
                                                               {"summary.json", summary.dump(2) + "\n"},
                                                               {"report.md", Report(summary, rows)},
                                                               {"campaign.json", campaign.dump(2) + "\n"}};
  for (const auto& [name, text] : files)
    if (auto ok = core::WriteFileAtomically(out_dir / name, text); !ok)
      return std::unexpected(core::Error::Io(ok.error(), out_dir / name));
  return out_dir / "results.csv";
}

std::expected<std::map<int, nlohmann::json>, core::Error> ReadRows(const std::filesystem::path& dir) {
  std::map<int, nlohmann::json> rows;
  std::error_code ec;
  const auto runs = dir / "runs";
  if (!std::filesystem::is_directory(runs, ec)) return rows;
  for (const auto& entry : std::filesystem::directory_iterator(runs, ec)) {
    const auto file = entry.path() / "row.json";
    if (!std::filesystem::exists(file, ec)) continue;  // not finished: redone by a rerun
    auto row = ReadJson(file);
    if (!row || !row->contains("index") || !(*row)["index"].is_number_integer())
      return std::unexpected(core::Error::BadInput(core::InputError{file, 0, 0, "index", "not a campaign row"}));
    const int index = (*row)["index"].get<int>();  // before the move: json's operator= takes its value first
    rows[index] = std::move(*row);
  }
  return rows;
}

}  // namespace homing::scenarios::campaign
