#pragma once
// One kind's configuration out of a loaded scenario, or a test failure naming the kind.
#include <stdexcept>
#include <string>

#include "homing/scenarios/scenario.hpp"

namespace homing::testutil {

template <typename Config>
const Config& ConfigOf(const homing::scenarios::Scenario& scenario) {
  const Config* c = scenario.As<Config>();
  if (c == nullptr) throw std::runtime_error("the scenario is of kind '" + scenario.kind() + "'");
  return *c;
}

}  // namespace homing::testutil
