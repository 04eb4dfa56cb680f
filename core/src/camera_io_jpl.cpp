// JPL CAHV / CAHVOR / CAHVORE camera model files (.cahv, .cahvor, .cahvore, .cmod text).
#include <fmt/format.h>

#include <cmath>
#include <map>
#include <sstream>

#include "camera_text.hpp"
#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_io.hpp"

namespace homing::core {

using camera_text::FileError;
using camera_text::LineOf;
using camera_text::ParseNumbers;
using camera_text::ReadCameraText;
using camera_text::Trim;

namespace {

// A JPL model file's numeric entries: key -> (numbers, first line). Text entries (Model,
// Serial, Camera, Name) are skipped; a line without '=' continues the previous key.
using JplValues = std::map<std::string, std::pair<std::vector<double>, int>>;

std::expected<JplValues, InputError> ReadJplValues(std::string_view text, const std::filesystem::path& name) {
  JplValues values;
  std::string last_key;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    std::string line(text.substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    if (Trim(line).empty()) {
      if (eol >= text.size()) break;
      continue;
    }
    const auto eq = line.find('=');
    std::string key, rest;
    if (eq == std::string::npos) {
      if (last_key.empty()) return std::unexpected(FileError(name, line_no, "", "expected 'KEY = values'"));
      key = last_key;  // continuation of a multi-line entry (e.g. the covariance S)
      rest = line;
    } else {
      key = Trim(line.substr(0, eq));
      rest = line.substr(eq + 1);
      last_key = key;
    }
    static const char* kText[] = {"Model", "Serial", "Camera", "Name"};
    if (std::find(std::begin(kText), std::end(kText), key) != std::end(kText)) continue;
    auto numbers = ParseNumbers(rest);
    if (!numbers) return std::unexpected(FileError(name, line_no, key, numbers.error()));
    auto& [vals, first_line] = values[key];
    if (vals.empty()) first_line = line_no;
    vals.insert(vals.end(), numbers->begin(), numbers->end());
    if (eol >= text.size()) break;
  }
  return values;
}

// C, A, H, V (required) and the image Dimensions.
std::expected<CahvCamera, InputError> JplCahv(JplValues& values, const std::filesystem::path& name, auto& vec3) {
  CahvCamera cahv;
  for (auto [key, dst] : {std::pair{"C", &cahv.C}, {"A", &cahv.A}, {"H", &cahv.H}, {"V", &cahv.V}}) {
    auto got = vec3(key, *dst);
    if (!got) return std::unexpected(got.error());
    if (!*got) return std::unexpected(FileError(name, 0, key, "missing (C, A, H and V are required)"));
  }
  if (const auto it = values.find("Dimensions"); it != values.end()) {
    const auto& d = it->second.first;
    if (d.size() != 2 || d[0] < 0 || d[1] < 0 || d[0] != std::floor(d[0]) || d[1] != std::floor(d[1])) {
      return std::unexpected(FileError(name, it->second.second, "Dimensions", "needs two non-negative integers"));
    }
    // Checked before the conversion: a double beyond int's range does not convert.
    if (d[0] > camera_text::kMaxImageSidePx || d[1] > camera_text::kMaxImageSidePx) {
      return std::unexpected(
          FileError(name, it->second.second, "Dimensions",
                    fmt::format("{} x {}: at most {} px a side", d[0], d[1], camera_text::kMaxImageSidePx)));
    }
    cahv.width_px = static_cast<int>(d[0]);
    cahv.height_px = static_cast<int>(d[1]);
  }
  if (auto ok = cahv.Validate(); !ok)
    return std::unexpected(FileError(name, values["A"].second, ok.error().field, ok.error().message));
  return cahv;
}

// CAHVORE's model type T and linearity P.
std::expected<double, InputError> JplLinearity(JplValues& values, const std::filesystem::path& name) {
  int type = 1;
  double param = 0.0;
  if (const auto it = values.find("T"); it != values.end()) {
    if (it->second.first.size() != 1)
      return std::unexpected(FileError(name, it->second.second, "T", "needs 1 integer"));
    type = static_cast<int>(it->second.first[0]);
  }
  if (const auto it = values.find("P"); it != values.end()) {
    if (it->second.first.size() != 1) return std::unexpected(FileError(name, it->second.second, "P", "needs 1 number"));
    param = it->second.first[0];
  } else if (type == 3) {
    return std::unexpected(FileError(name, 0, "P", "CAHVORE type 3 needs the linearity P"));
  }
  auto lin = CahvoreLinearity(type, param);
  if (!lin) return std::unexpected(FileError(name, values["T"].second, "T", lin.error()));
  return *lin;
}

}  // namespace

std::expected<CahvModel, InputError> ParseJplCameraModel(std::string_view text, const std::filesystem::path& name) {
  auto read = ReadJplValues(text, name);
  if (!read) return std::unexpected(read.error());
  JplValues& values = *read;
  auto vec3 = [&](const char* key, Vec3& out) -> std::expected<bool, InputError> {
    const auto it = values.find(key);
    if (it == values.end()) return false;
    if (it->second.first.size() != 3) {
      return std::unexpected(
          FileError(name, it->second.second, key, fmt::format("needs 3 numbers (got {})", it->second.first.size())));
    }
    out = Vec3(it->second.first[0], it->second.first[1], it->second.first[2]);
    return true;
  };
  auto cahv = JplCahv(values, name, vec3);
  if (!cahv) return std::unexpected(cahv.error());
  CahvorCamera cahvor{*cahv, cahv->A, Vec3::Zero()};
  auto has_o = vec3("O", cahvor.O);
  if (!has_o) return std::unexpected(has_o.error());
  auto has_r = vec3("R", cahvor.R);
  if (!has_r) return std::unexpected(has_r.error());
  if (*has_o != *has_r) {
    return std::unexpected(FileError(name, 0, *has_o ? "R" : "O", "CAHVOR needs both O and R"));
  }
  Vec3 E;
  auto has_e = vec3("E", E);
  if (!has_e) return std::unexpected(has_e.error());
  if (!*has_o) {
    if (*has_e) return std::unexpected(FileError(name, values["E"].second, "E", "CAHVORE needs O and R too"));
    return CahvModel{*cahv};
  }
  if (auto ok = cahvor.Validate(); !ok)
    return std::unexpected(FileError(name, values["O"].second, ok.error().field, ok.error().message));
  if (!*has_e) return CahvModel{cahvor};
  auto lin = JplLinearity(values, name);
  if (!lin) return std::unexpected(lin.error());
  return CahvModel{CahvoreCamera{cahvor, E, *lin}};
}

std::expected<CahvModel, InputError> ReadJplCameraModel(const std::filesystem::path& path) {
  auto text = ReadCameraText(path);
  if (!text) return std::unexpected(text.error());
  return ParseJplCameraModel(*text, path);
}

std::string FormatJplCameraModel(const CahvModel& model) {
  const CahvCamera& cahv = std::visit(
      [](const auto& m) -> const CahvCamera& {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, CahvCamera>) {
          return m;
        } else if constexpr (std::is_same_v<T, CahvorCamera>) {
          return m.cahv;
        } else {
          return m.cahvor.cahv;
        }
      },
      model);
  const char* kind = std::holds_alternative<CahvCamera>(model)     ? "CAHV"
                     : std::holds_alternative<CahvorCamera>(model) ? "CAHVOR"
                                                                   : "CAHVORE";
  auto v3 = [](const char* key, const Vec3& v) {
    return fmt::format("{} = {:.17g} {:.17g} {:.17g}\n", key, v.x(), v.y(), v.z());
  };
  std::string out = fmt::format("# written by homing\nModel = {} = camera,cmod\n\n", kind);
  out += fmt::format("Dimensions = {} {}\n\n", cahv.width_px, cahv.height_px);
  out += v3("C", cahv.C) + v3("A", cahv.A) + v3("H", cahv.H) + v3("V", cahv.V);
  if (const auto* m = std::get_if<CahvorCamera>(&model)) out += v3("O", m->O) + v3("R", m->R);
  if (const auto* m = std::get_if<CahvoreCamera>(&model)) {
    out += v3("O", m->cahvor.O) + v3("R", m->cahvor.R) + v3("E", m->E);
    if (m->linearity == 1.0) {
      out += "T = 1\n";
    } else if (m->linearity == 0.0) {
      out += "T = 2\n";
    } else {
      out += fmt::format("T = 3\nP = {:.17g}\n", m->linearity);
    }
  }
  // Derived quantities, as JPL tools write them; readers recompute them.
  out += fmt::format("\nHs = {:.17g}\nHc = {:.17g}\nVs = {:.17g}\nVc = {:.17g}\n", cahv.Hs(), cahv.Hc(), cahv.Vs(),
                     cahv.Vc());
  return out;
}

std::expected<void, std::string> WriteJplCameraModel(const std::filesystem::path& path, const CahvModel& model) {
  return WriteFileAtomically(path, FormatJplCameraModel(model));
}

}  // namespace homing::core
