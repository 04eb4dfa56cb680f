#include <fmt/format.h>

#include "homing/scenarios/reference_checks.hpp"
#include "homing/scenarios/stereo_sequence.hpp"

namespace homing::scenarios {

std::vector<core::InputError> CheckStereoFiles(const YamlFields& root, StereoSequenceSpec& spec) {
  InputErrors out;
  auto s = OpenStereoSequence(spec);
  if (!s) {
    const core::InputError& e = s.error().where;
    AtField(root, e.field.empty() ? "left" : e.field, e.message, out);
    return out;
  }
  int bad = 0;
  for (std::size_t k = 0; k < s->left.size(); ++k) {
    if (auto pair = ReadStereoPair(*s, k); !pair && ++bad <= 5) AtField(root, "left", pair.error().ToString(), out);
  }
  if (bad == 0) spec.opened = std::make_shared<const StereoSequence>(std::move(*s));
  if (bad > 5) AtField(root, "left", fmt::format("{} pairs in all are unreadable or of the wrong size", bad), out);
  return out;
}

}  // namespace homing::scenarios
