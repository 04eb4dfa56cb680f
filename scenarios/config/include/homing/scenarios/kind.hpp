#pragma once
// The protocol every scenario kind follows. A kind declares, in its own folder of a kinds
// library (rendezvous_kinds/, rover_kinds/), its name, its parser (which reads its fields
// with their defaults and ranges), the placeholders `--print-defaults` needs, the check of
// the files it names, and its run: the job, its outputs written atomically, and its goal
// rule checked on the result. The CLI and the scenario readers find kinds by name in the
// registry (registry/), with no branch per kind.
#include <expected>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/scenarios/scenario.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

struct RunContext {
  std::filesystem::path out_dir;
  bool video = false;  // also write the kind's overlay video(s)
};

// A kind's goal, checked on its result: whether it was met and the rule that was checked.
struct GoalVerdict {
  bool met = false;
  std::string rule;
};

// What a run left beside summary.json.
struct KindOutcome {
  GoalVerdict goal;
  std::vector<std::string> files;
};

struct Kind {
  std::string name;     // as `kind:` spells it
  std::string summary;  // one line, for listings
  // Fields a kind cannot do without (a user's files): what `--print-defaults` reads in
  // their place, marked "required".
  std::string required_yaml;
  // Optional blocks a default run leaves out (a list of bands, a lighting schedule): examples
  // (each read on its own: some exclude each other), only for `--print-defaults` and the
  // schema, marked optional.
  std::vector<std::string> optional_yaml;
  std::function<std::expected<Scenario, core::InputError>(const YamlFields&)> parse;
  std::function<std::expected<KindOutcome, core::Error>(const Scenario&, const RunContext&)> run;
  // Opens and checks the files the parsed scenario names (cameras, poses, .cao, meshes,
  // images), each problem one error, and keeps what it opened in the scenario for the run
  // (each file read once: what was checked is what runs); empty: the kind names none.
  std::function<std::vector<core::InputError>(const YamlFields&, Scenario&)> check_files;
};

class KindRegistry {
 public:
  // The process's registry, with the built-in kinds (kinds/kinds.cpp, one line each).
  static const KindRegistry& Global();

  const Kind* Find(std::string_view name) const;
  std::vector<std::string> Names() const;
  std::string NameList() const;  // "closed_loop, open_loop, ..."

 private:
  std::vector<Kind> kinds_;
};

// Runs the scenario's kind: the job, its outputs and its goal.
std::expected<KindOutcome, core::Error> RunKind(const Scenario& scenario, const RunContext& context);

}  // namespace homing::scenarios
