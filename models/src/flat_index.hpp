#pragma once
// An open-addressing hash index from a small fixed-size key to an int, for the welds and
// grids of mesh loading: one flat table instead of a node per key (on a 10^6-triangle mesh
// std::unordered_map's allocations and pointer chasing were most of the time).
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

namespace homing::models {

template <typename T, std::size_t N>
std::uint64_t MixKey(const std::array<T, N>& key) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (const T k : key) {
    h ^= static_cast<std::uint64_t>(k) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xBF58476D1CE4E5B9ull;
  }
  return h ^ (h >> 31);
}

template <typename Key>
class FlatIndex {
 public:
  explicit FlatIndex(std::size_t expected)
      : keys_(std::bit_ceil(std::max<std::size_t>(2 * expected, 16))),
        values_(keys_.size(), -1),
        mask_(keys_.size() - 1) {}

  // The value under key, or `value` newly stored under it (then second is true).
  std::pair<int, bool> Emplace(const Key& key, int value) {
    if (2 * (size_ + 1) > keys_.size()) Grow();
    std::size_t slot = MixKey(key) & mask_;
    for (; values_[slot] >= 0; slot = (slot + 1) & mask_)
      if (keys_[slot] == key) return {values_[slot], false};
    keys_[slot] = key, values_[slot] = value, ++size_;
    return {value, true};
  }

 private:
  void Grow() {
    FlatIndex bigger(keys_.size());
    for (std::size_t s = 0; s < keys_.size(); ++s)
      if (values_[s] >= 0) bigger.Emplace(keys_[s], values_[s]);
    *this = std::move(bigger);
  }

  std::vector<Key> keys_;
  std::vector<int> values_;  // -1: an empty slot
  std::size_t mask_, size_ = 0;
};

}  // namespace homing::models
