#include "run_summary.hpp"

#include <algorithm>
#include <cmath>

namespace homing::scenarios {

sim::Lighting NominalSun() {
  sim::Lighting l;
  l.ambient = 0.03;
  l.suns.push_back({core::Vec3(0.35, 0.25, 0.9).normalized(), 1.0, true});
  return l;
}

nlohmann::json StatsJson(const std::vector<double>& v, bool absolute) {
  double mean = 0, max = 0, sd = 0;
  if (!v.empty()) {
    for (double x : v) {
      const double a = absolute ? std::abs(x) : x;
      mean += a;
      max = std::max(max, a);
    }
    mean /= v.size();
    for (double x : v) sd += std::pow((absolute ? std::abs(x) : x) - mean, 2);
    sd = std::sqrt(sd / v.size());
  }
  return {{"mean", mean}, {"max", max}, {"sd", sd}};
}

nlohmann::json PoseErrorJson(const std::vector<double> (&e)[6]) {
  nlohmann::json j;
  const char* names[6] = {"x_pct", "y_pct", "z_pct", "rot_x_deg", "rot_y_deg", "rot_z_deg"};
  for (int i = 0; i < 6; ++i) j[names[i]] = StatsJson(e[i], true);
  return j;
}

}  // namespace homing::scenarios
