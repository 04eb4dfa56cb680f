#pragma once
// The benches' timing rule: the median of n timed calls after three untimed warm-up calls
// (first-touch allocations and cold caches are not the steady state being measured).
#include <algorithm>
#include <chrono>
#include <type_traits>
#include <vector>

namespace homing::bench {

// f is called as f(i) with the call's index when it takes one, else as f().
template <typename F>
double MedianMs(int n, F&& f) {
  const auto call = [&](int i) {
    if constexpr (std::is_invocable_v<F&, int>)
      f(i);
    else
      f();
  };
  for (int i = 0; i < 3; ++i) call(i);
  std::vector<double> ms;
  for (int i = 0; i < n; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    call(i);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

}  // namespace homing::bench
