// Scenario YAML as every scenario kind reads it: LoadYamlFile (its checks for what
// yaml-cpp misreads) and then every typed read of every key, nested maps and lists of
// maps included, as the parsers do; an error is fine, a crash, hang or leak is not.
#include <cstddef>
#include <cstdint>

#include "fuzz_file.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace {

void ReadAll(const homing::scenarios::YamlFields& f, int depth) {
  if (depth > 8) return;
  for (const std::string& key : f.Keys()) {
    double d = 0;
    int i = 0;
    bool b = false;
    std::string s;
    homing::core::Vec3 v = homing::core::Vec3::Zero();
    std::vector<double> dl;
    std::vector<std::string> sl;
    (void)f.Read(key, d), (void)f.Read(key, i), (void)f.Read(key, b), (void)f.Read(key, s);
    (void)f.Read(key, v), (void)f.Read(key, dl), (void)f.Read(key, sl);
    (void)f.PathOf(s);
    if (auto child = f.Child(key)) ReadAll(*child, depth + 1);
    if (auto items = f.Items(key))
      for (const auto& item : *items) ReadAll(item, depth + 1);
  }
  (void)f.AllowOnly({"kind", "name", "seed"});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = homing::fuzz::WriteInput(data, size, ".yaml");
  if (auto root = homing::scenarios::LoadYamlFile(file)) ReadAll(*root, 0);
  return 0;
}
