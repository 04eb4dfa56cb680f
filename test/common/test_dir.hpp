#pragma once
// A test's scratch directory, <temp>/homing_<name>_<pid>: created empty on construction
// and removed with its contents on destruction, so an ASSERT that returns early leaves
// nothing behind. Set HOMING_KEEP_TEST_FILES to keep it for looking at a failure.
// C++17 (the ViSP oracle tests use it too).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace homing::testutil {

class TestDir {
 public:
  explicit TestDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("homing_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TestDir() {
    std::error_code ignored;  // a destructor must not throw; a leftover temp dir is harmless
    if (std::getenv("HOMING_KEEP_TEST_FILES") == nullptr) std::filesystem::remove_all(path_, ignored);
  }
  TestDir(const TestDir&) = delete;
  TestDir& operator=(const TestDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& p) const { return path_ / p; }

 private:
  std::filesystem::path path_;
};

}  // namespace homing::testutil
