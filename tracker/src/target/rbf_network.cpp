#include "homing/tracker/target/rbf_network.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

namespace homing::tracker::target {

std::expected<void, core::InputError> RbfNetworkParams::Validate() const {
  if (!(max_influence > 0.0f))
    return std::unexpected(core::FieldError("max_influence", fmt::format("must be > 0 (got {})", max_influence)));
  if (!(min_influence >= 0.0f && min_influence < max_influence))
    return std::unexpected(
        core::FieldError("min_influence", fmt::format("must be in [0, max_influence) (got {})", min_influence)));
  if (max_neurons < 1 || max_neurons > 100000)
    return std::unexpected(core::FieldError("max_neurons", fmt::format("must be 1..100000 (got {})", max_neurons)));
  if (max_counter_examples < 0 || max_counter_examples > 100000)
    return std::unexpected(
        core::FieldError("max_counter_examples", fmt::format("must be 0..100000 (got {})", max_counter_examples)));
  return {};
}

float L1Distance(const float* a, const float* b, int n) {
  float d = 0.0f;
#pragma omp simd reduction(+ : d)
  for (int i = 0; i < n; ++i) d += std::abs(a[i] - b[i]);
  return d;
}

bool RbfNetwork::Learn(const std::vector<float>& v, int category, bool even_if_recognized) {
  const int n = static_cast<int>(v.size());
  bool covered = false;
  float nearest_other = params_.max_influence;
  for (RbfNeuron& neuron : neurons_) {
    const float d = L1Distance(neuron.prototype.data(), v.data(), n);
    if (neuron.category == category) {
      covered |= d < neuron.influence;
    } else {
      nearest_other = std::min(nearest_other, d);
      neuron.influence = std::min(neuron.influence, d);  // v is its counter-example now
    }
  }
  if ((covered && !even_if_recognized) || static_cast<int>(neurons_.size()) >= params_.max_neurons) return false;
  float field = nearest_other;
  for (const auto& c : counter_examples_) field = std::min(field, L1Distance(c.data(), v.data(), n));
  neurons_.push_back({v, category, field});
  return true;
}

void RbfNetwork::CounterExample(const std::vector<float>& v) {
  const int n = static_cast<int>(v.size());
  for (RbfNeuron& neuron : neurons_)
    neuron.influence = std::min(neuron.influence, L1Distance(neuron.prototype.data(), v.data(), n));
  if (params_.max_counter_examples == 0) return;
  if (static_cast<int>(counter_examples_.size()) < params_.max_counter_examples) {
    counter_examples_.push_back(v);
  } else {
    counter_examples_[next_counter_] = v;
    next_counter_ = (next_counter_ + 1) % counter_examples_.size();
  }
}

RbfNetwork::Response RbfNetwork::Respond(const float* v, int category) const {
  Response r;
  for (const RbfNeuron& neuron : neurons_) {
    if (neuron.category != category || !(neuron.influence >= params_.min_influence)) continue;
    const float d = L1Distance(neuron.prototype.data(), v, static_cast<int>(neuron.prototype.size()));
    if (d < neuron.influence) ++r.firing, r.best_ratio = std::min(r.best_ratio, d / neuron.influence);
  }
  return r;
}

int RbfNetwork::Count(int category) const {
  return static_cast<int>(std::ranges::count_if(neurons_, [&](const RbfNeuron& n) { return n.category == category; }));
}

}  // namespace homing::tracker::target
