// Campaign files: parsing, checks, and run i's scenario (seed 000's Monte Carlo practice:
// every run reproducible from its index alone).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "campaign_internal.hpp"
#include "homing/core/atomic_file.hpp"
#include "homing/scenarios/campaign.hpp"
#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

namespace campaign {

std::expected<std::vector<PathStep>, std::string> ParseFieldPath(const std::string& path) {
  if (path.empty() || path.size() > 500 || path.back() == '.')
    return std::unexpected("must be a dotted path of 1-500 characters, not ending in '.'");
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return std::unexpected("an unclosed or empty [ ]");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
        return std::unexpected(fmt::format("'[{}]' is not a list index", digits));
      steps.push_back({"", std::stoi(digits)});
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) return std::unexpected("an empty field name");
    steps.push_back({key, -1});
    i = end == std::string::npos ? path.size() : (path[end] == '.' ? end + 1 : end);
  }
  if (steps.empty() || steps.front().index >= 0) return std::unexpected("must start with a field name");
  return steps;
}

}  // namespace campaign

namespace {

using campaign::ParseFieldPath;
using campaign::PathStep;

// Sets the value at path in root; maps on the way are created, list items must exist.
std::expected<void, std::string> SetField(YAML::Node root, const std::string& path, const YAML::Node& value) {
  auto steps = ParseFieldPath(path);
  if (!steps) return std::unexpected(steps.error());
  YAML::Node node = root;
  for (std::size_t s = 0; s < steps->size(); ++s) {
    const PathStep& step = (*steps)[s];
    const bool last = s + 1 == steps->size();
    if (step.index >= 0) {
      if (!node.IsSequence() || step.index >= static_cast<int>(node.size()))
        return std::unexpected(fmt::format("the base scenario has no list item [{}] there", step.index));
      if (last)
        node[step.index] = value;
      else
        node.reset(node[step.index]);
      continue;
    }
    if (!node.IsMap() && !node.IsNull()) return std::unexpected(fmt::format("'{}' is not inside a map", step.key));
    if (last)
      node[step.key] = value;
    else {
      if (!node[step.key]) node[step.key] = YAML::Node(YAML::NodeType::Map);
      node.reset(node[step.key]);
    }
  }
  return {};
}

std::string Fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

}  // namespace

namespace {

std::expected<CampaignVary, core::InputError> ParseVary(const YamlFields& item) {
  HOMING_TRY(item.AllowOnly({"field", "uniform", "normal", "choice", "index", "index_from"}));
  CampaignVary v;
  HOMING_TRY(item.Read("field", v.field));
  if (v.field.empty()) return std::unexpected(item.ErrorAt("field", "missing (a dotted path into the scenario)"));
  if (auto ok = ParseFieldPath(v.field); !ok) return std::unexpected(item.ErrorAt("field", ok.error()));
  int laws = 0;
  for (const char* law : {"uniform", "normal", "choice", "index", "index_from"}) laws += item.Raw(law).IsDefined();
  if (laws != 1)
    return std::unexpected(item.ErrorAt("field", "needs exactly one of: uniform, normal, choice, index, index_from"));
  std::vector<double> ab;
  if (item.Raw("uniform").IsDefined()) {
    HOMING_TRY(item.Read("uniform", ab));
    if (ab.size() != 2 || !(ab[0] <= ab[1])) return std::unexpected(item.ErrorAt("uniform", "must be [low, high]"));
    v.law = CampaignVary::Law::kUniform, v.a = ab[0], v.b = ab[1];
  } else if (item.Raw("normal").IsDefined()) {
    HOMING_TRY(item.Read("normal", ab));
    if (ab.size() != 2 || !(ab[1] >= 0)) return std::unexpected(item.ErrorAt("normal", "must be [mean, sigma >= 0]"));
    v.law = CampaignVary::Law::kNormal, v.a = ab[0], v.b = ab[1];
  } else if (item.Raw("choice").IsDefined()) {
    const YAML::Node c = item.Raw("choice");
    if (!c.IsSequence() || c.size() == 0 || c.size() > 10000)
      return std::unexpected(item.ErrorAt("choice", "must be a list of 1 to 10000 values"));
    for (const auto& n : c) v.choices.push_back(YAML::Clone(n));
    v.law = CampaignVary::Law::kChoice;
  } else if (item.Raw("index_from").IsDefined()) {
    int first = 0;  // e.g. a generated satellite's seed from the test split on (1000)
    HOMING_TRY(item.Read("index_from", first, {0.0, 1e9, ""}));
    v.law = CampaignVary::Law::kIndex, v.a = first;
  } else {
    bool index = false;
    HOMING_TRY(item.Read("index", index));
    if (!index) return std::unexpected(item.ErrorAt("index", "must be true (the run's index)"));
    v.law = CampaignVary::Law::kIndex;
  }
  return v;
}

std::expected<void, core::InputError> ParseOutputs(const YamlFields& root, CampaignConfig& c) {
  auto metrics = root.Child("metrics");
  if (!metrics) return std::unexpected(metrics.error());
  for (const std::string& name : metrics->Keys()) {
    CampaignMetric m{name, ""};
    HOMING_TRY(metrics->Read(name, m.path));
    if (m.path.empty()) return std::unexpected(metrics->ErrorAt(name, "must be a dotted path into summary.json"));
    c.metrics.push_back(m);
  }
  auto success = root.Items("success");
  if (!success) return std::unexpected(success.error());
  for (const auto& item : *success) {
    HOMING_TRY(item.AllowOnly({"metric", "min", "max"}));
    CampaignSuccess s;
    double bound = 0.0;
    HOMING_TRY(item.Read("metric", s.metric));
    if (s.metric.empty()) return std::unexpected(item.ErrorAt("metric", "missing"));
    if (!c.metrics.empty() &&
        std::none_of(c.metrics.begin(), c.metrics.end(), [&](const CampaignMetric& m) { return m.name == s.metric; }))
      return std::unexpected(item.ErrorAt("metric", fmt::format("'{}' is not one of metrics", s.metric)));
    if (item.Raw("min").IsDefined()) {
      HOMING_TRY(item.Read("min", bound));
      s.min = bound;
    }
    if (item.Raw("max").IsDefined()) {
      HOMING_TRY(item.Read("max", bound));
      s.max = bound;
    }
    if (!s.min && !s.max) return std::unexpected(item.ErrorAt("metric", "needs min, max or both"));
    c.success.push_back(s);
  }
  return {};
}

// Run 0's scenario must load: a typo in a field path or a value out of range is the
// campaign file's error, found before any run starts.
std::expected<void, core::InputError> CheckRunZero(const YamlFields& root, const CampaignConfig& c) {
  auto draw = DrawRun(c, 0);
  if (!draw) return std::unexpected(root.ErrorAt(c.vary.empty() ? "set" : "vary", draw.error()));
  static int counter = 0;
  std::error_code ec;  // TMPDIR naming no folder: fall back to /tmp rather than throw
  auto tmp_dir = std::filesystem::temp_directory_path(ec);
  if (ec) tmp_dir = "/tmp";
  const auto tmp = tmp_dir / fmt::format("homing-campaign-check-{}-{}.yaml", static_cast<long>(::getpid()), counter++);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << draw->scenario_yaml;
  }
  auto loaded = LoadScenario(tmp, c.scenario.parent_path());
  std::filesystem::remove(tmp, ec);
  if (!loaded)
    return std::unexpected(root.ErrorAt("scenario", fmt::format("run 0's scenario (the base with set and vary): {}: {}",
                                                                loaded.error().field, loaded.error().message)));
  return {};
}

}  // namespace

std::expected<CampaignConfig, core::InputError> LoadCampaign(const std::filesystem::path& file) {
  auto root = LoadYamlFile(file);
  if (!root) return std::unexpected(root.error());
  HOMING_TRY(root->AllowOnly({"campaign", "scenario", "runs", "seed", "set", "vary", "metrics", "success"}));
  CampaignConfig c;
  c.file = file;
  std::string scenario;
  int seed = 1;
  HOMING_TRY(root->Read("campaign", c.name));
  HOMING_TRY(root->Read("scenario", scenario));
  HOMING_TRY(root->Read("runs", c.runs));
  HOMING_TRY(root->Read("seed", seed));
  if (c.name.empty() || c.name.size() > 100 || c.name.find_first_of("/\\\n") != std::string::npos)
    return std::unexpected(root->ErrorAt("campaign", "missing, or not a name of 1-100 characters without / or \\"));
  if (scenario.empty()) return std::unexpected(root->ErrorAt("scenario", "missing (the base scenario file)"));
  if (c.runs < 1 || c.runs > 1000000) return std::unexpected(root->ErrorAt("runs", "must be 1..1000000"));
  if (seed < 0) return std::unexpected(root->ErrorAt("seed", "must be >= 0"));
  c.seed = static_cast<std::uint64_t>(seed);
  c.scenario = root->PathOf(scenario);
  auto base = LoadYamlFile(c.scenario);
  if (!base) return std::unexpected(root->ErrorAt("scenario", base.error().ToString()));
  c.base = YAML::LoadFile(c.scenario.string());
  auto set = root->Child("set");
  if (!set) return std::unexpected(set.error());
  YAML::Node with_set = YAML::Clone(c.base);  // each path checked where DrawRun applies it
  for (const std::string& key : set->Keys()) {
    if (auto ok = ParseFieldPath(key); !ok) return std::unexpected(set->ErrorAt(key, ok.error(), true));
    if (auto ok = SetField(with_set, key, YAML::Clone(set->Raw(key))); !ok)
      return std::unexpected(set->ErrorAt(key, ok.error(), true));
    c.set.emplace_back(key, YAML::Clone(set->Raw(key)));
  }
  auto vary = root->Items("vary");
  if (!vary) return std::unexpected(vary.error());
  for (const auto& item : *vary) {
    auto v = ParseVary(item);
    if (!v) return std::unexpected(v.error());
    if (auto ok = SetField(YAML::Clone(with_set), v->field, YAML::Node(0)); !ok)
      return std::unexpected(item.ErrorAt("field", ok.error()));
    c.vary.push_back(std::move(*v));
  }
  HOMING_TRY(ParseOutputs(*root, c));
  auto campaign_text = core::ReadTextFile(file), base_text = core::ReadTextFile(c.scenario);
  if (!campaign_text || !base_text) return std::unexpected(root->ErrorAt("scenario", "cannot be read"));
  c.fingerprint = Fnv1a(*campaign_text + '\0' + *base_text);
  HOMING_TRY(CheckRunZero(*root, c));
  return c;
}

std::expected<CampaignDraw, std::string> DrawRun(const CampaignConfig& config, int index) {
  // Run i's draws come from (seed, i) alone: the same on any shard or machine.
  std::seed_seq seq{static_cast<std::uint32_t>(config.seed), static_cast<std::uint32_t>(config.seed >> 32),
                    static_cast<std::uint32_t>(index), 0x686f6d69u};
  std::mt19937_64 rng(seq);
  YAML::Node root = YAML::Clone(config.base);
  CampaignDraw draw;
  if (root["seed"]) root["seed"] = config.seed + static_cast<std::uint64_t>(index);
  for (const auto& [path, value] : config.set)
    if (auto ok = SetField(root, path, value); !ok) return std::unexpected(fmt::format("set {}: {}", path, ok.error()));
  for (const CampaignVary& v : config.vary) {
    YAML::Node value;
    switch (v.law) {
      case CampaignVary::Law::kUniform:
        value = fmt::format("{}", std::uniform_real_distribution<double>(v.a, v.b)(rng));
        break;
      case CampaignVary::Law::kNormal:
        value = fmt::format("{}", v.b > 0 ? std::normal_distribution<double>(v.a, v.b)(rng) : v.a);
        break;
      case CampaignVary::Law::kChoice:
        value = YAML::Clone(v.choices[std::uniform_int_distribution<std::size_t>(0, v.choices.size() - 1)(rng)]);
        break;
      case CampaignVary::Law::kIndex:
        value = fmt::format("{}", static_cast<std::int64_t>(v.a) + index);
        break;
    }
    if (auto ok = SetField(root, v.field, value); !ok)
      return std::unexpected(fmt::format("vary {}: {}", v.field, ok.error()));
    YAML::Emitter e;
    e << value;
    draw.values.emplace_back(v.field, e.c_str());
  }
  YAML::Emitter out;
  out << root;
  draw.scenario_yaml = std::string(out.c_str()) + "\n";
  return draw;
}

}  // namespace homing::scenarios
