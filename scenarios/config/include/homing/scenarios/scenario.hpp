#pragma once
// A scenario of any kind: the kind's name and its typed configuration. Kinds are found by
// name in the kind registry (kind.hpp); a caller that needs one kind's fields asks for
// them by type.
#include <any>
#include <string>

namespace homing::scenarios {

class Scenario {
 public:
  Scenario() = default;
  template <typename Config>
  Scenario(std::string kind, Config config) : kind_(std::move(kind)), config_(std::move(config)) {}

  const std::string& kind() const { return kind_; }
  // The configuration, where it is a Config; else nullptr.
  template <typename Config>
  const Config* As() const {
    return std::any_cast<Config>(&config_);
  }
  template <typename Config>
  Config* As() {
    return std::any_cast<Config>(&config_);
  }

 private:
  std::string kind_;
  std::any config_;
};

}  // namespace homing::scenarios
