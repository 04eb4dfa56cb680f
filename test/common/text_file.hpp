#pragma once
// Whole-file text helpers for the tests' scenario files and outputs (bytes as they are).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace homing::testutil {

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void Write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace homing::testutil
