#pragma once
// The radial-basis-function network of seed 003 (section 2.2): neurons hold a prototype
// vector W_n, a category and an influence field; an input F fires neuron n when
// D(n) = |W_n - F| (the L1 distance) lies inside its field. The field is the shortest
// distance to a counter-example (of another category, or clutter): learning a vector
// shrinks every other-category neuron it falls inside, and a counter-example (clutter,
// category 0) shrinks every neuron it falls inside; a new neuron starts with the
// distance to the nearest counter-example seen (capped at max_influence).
#include <expected>

#include <limits>
#include <string>
#include <vector>
#include "homing/core/input_error.hpp"

namespace homing::tracker::target {

struct RbfNetworkParams {
  float max_influence = std::numeric_limits<float>::infinity();  // a new neuron's field at most
  float min_influence = 1.0f;      // a neuron shrunk below this no longer fires (degenerate)
  int max_neurons = 500;           // learning stops there (the network's memory)
  int max_counter_examples = 256;  // the most recent kept, to size new neurons' fields

  std::expected<void, core::InputError> Validate() const;
};

struct RbfNeuron {
  std::vector<float> prototype;
  int category = 1;  // >= 1; 0 is clutter
  float influence = 0.0f;
};

class RbfNetwork {
 public:
  explicit RbfNetwork(RbfNetworkParams params = {}) : params_(params) {}

  // Learns v as `category` (>= 1): shrinks the other categories' neurons it fires, and
  // commits a neuron unless one of its own category fires on it already (or always, with
  // `even_if_recognized`: seed 003's policy strengthening a weak response). True if committed.
  bool Learn(const std::vector<float>& v, int category, bool even_if_recognized = false);
  // Clutter: shrinks every neuron v fires to its distance; kept to size later neurons.
  void CounterExample(const std::vector<float>& v);

  // The neurons of `category` that v fires and the smallest distance over field among them
  // (infinity if none).
  struct Response {
    int firing = 0;
    float best_ratio = std::numeric_limits<float>::infinity();
  };
  Response Respond(const float* v, int category) const;

  const std::vector<RbfNeuron>& neurons() const { return neurons_; }
  int Count(int category) const;
  const RbfNetworkParams& params() const { return params_; }

 private:
  RbfNetworkParams params_;
  std::vector<RbfNeuron> neurons_;
  std::vector<std::vector<float>> counter_examples_;  // a ring of the most recent
  std::size_t next_counter_ = 0;
};

// |a - b|, L1, over n entries.
float L1Distance(const float* a, const float* b, int n);

}  // namespace homing::tracker::target
