#include "homing/models/cao_io.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <memory>
#include <set>

#include "homing/core/atomic_file.hpp"

namespace homing::models {
namespace {

using core::InputError;

struct Token {
  std::string text;
  int column = 0;  // 1-based
};

struct Line {
  int number = 0;
  std::string text;
  std::vector<Token> tokens;
};

std::vector<Token> Tokenize(const std::string& s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i >= s.size()) break;
    const std::size_t b = i;
    if (s[i] == '"') {  // a quoted value runs to the closing quote
      ++i;
      while (i < s.size() && s[i] != '"') ++i;
      ++i;
    } else {
      while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) {
        if (s[i] == '"') {  // name="a b": keep the quoted part in the token
          ++i;
          while (i < s.size() && s[i] != '"') ++i;
        }
        ++i;
      }
    }
    out.push_back({s.substr(b, std::min(i, s.size()) - b), static_cast<int>(b) + 1});
  }
  return out;
}

class CaoParser {
 public:
  // Every include of one top-level read draws on one budget: a tree of includes that each
  // load the next file several times would otherwise grow exponentially.
  struct IncludeBudget {
    int files = 0;
    std::size_t bytes = 0;
  };
  static constexpr int kMaxIncludedFiles = 256;
  static constexpr std::size_t kMaxIncludedBytes = std::size_t{64} << 20;

  CaoParser(std::string_view text, std::filesystem::path file, std::vector<std::filesystem::path> stack,
            std::shared_ptr<IncludeBudget> budget = std::make_shared<IncludeBudget>())
      : file_(std::move(file)), stack_(std::move(stack)), budget_(std::move(budget)) {
    int n = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
      const std::size_t eol = std::min(text.find('\n', pos), text.size());
      std::string s(text.substr(pos, eol - pos));
      if (!s.empty() && s.back() == '\r') s.pop_back();  // Windows line endings
      ++n;
      // Blank by isspace (\v and \f too: Tokenize's rule) or a comment: no line to parse.
      auto tokens = Tokenize(s);
      if (!tokens.empty() && tokens.front().text[0] != '#') lines_.push_back({n, s, std::move(tokens)});
      if (eol >= text.size()) break;
      pos = eol + 1;
    }
  }

  std::expected<LineModel, InputError> Parse() {
    auto header = Next("header");
    if (!header) return std::unexpected(header.error());
    const std::string& h = header->tokens[0].text;
    if (h != "V1" && h != "V2") return Err(*header, header->tokens[0], "header", "expected V1 or V2, got '" + h + "'");
    version_ = h == "V2" ? 2 : 1;
    LineModel model;
    // Includes: load("file.cao", t=[..], tu=[..]) lines before the point count.
    while (index_ < lines_.size() && lines_[index_].tokens[0].text.rfind("load", 0) == 0) {
      if (auto ok = ParseLoad(lines_[index_++], model); !ok) return std::unexpected(ok.error());
    }
    Block block;
    block.base = static_cast<int>(model.points.size());
    if (auto ok = ParsePoints(model, block); !ok) return std::unexpected(ok.error());
    if (auto ok = ParseLines(model, block); !ok) return std::unexpected(ok.error());
    if (auto ok = ParseFacesFromLines(model, block); !ok) return std::unexpected(ok.error());
    // Lines that bound a face are its edges, not standalone lines (as ViSP does).
    for (auto it = block.lines_in_faces.rbegin(); it != block.lines_in_faces.rend(); ++it)
      model.lines.erase(model.lines.begin() + *it);
    if (auto ok = ParseFacesFromPoints(model, block); !ok) return std::unexpected(ok.error());
    // Cylinders and circles are optional at the end of old files.
    if (index_ < lines_.size())
      if (auto ok = ParseCylinders(model, block); !ok) return std::unexpected(ok.error());
    if (index_ < lines_.size())
      if (auto ok = ParseCircles(model, block); !ok) return std::unexpected(ok.error());
    if (index_ < lines_.size()) {
      const Line& l = lines_[index_];
      return Err(l, l.tokens[0], "", "unexpected content after the circles block");
    }
    return model;
  }

 private:
  // This file's own block: its first point in the model, its counts, its lines' points and
  // the lines that bound a face.
  struct Block {
    int base = 0, n_points = 0, n_lines = 0, line_base = 0;
    std::vector<std::pair<int, int>> line_points;
    std::set<int> lines_in_faces;
  };

  std::expected<void, InputError> ParsePoints(LineModel& model, Block& block) {
    auto n = Count("points");
    if (!n) return std::unexpected(n.error());
    block.n_points = *n;
    for (int k = 0; k < *n; ++k) {
      auto l = Next(fmt::format("point {} of {}", k, *n));
      if (!l) return std::unexpected(l.error());
      core::Vec3 p;
      for (int c = 0; c < 3; ++c) {
        auto v = Number(*l, c, fmt::format("point[{}]", k));
        if (!v) return std::unexpected(v.error());
        p[c] = *v;
      }
      if (version_ == 2 && l->tokens.size() < 5)
        return Err(*l, l->tokens.back(), fmt::format("point[{}]", k), "V2 points need x y z i j");
      model.points.push_back(p);
    }
    return {};
  }

  std::expected<void, InputError> ParseLines(LineModel& model, Block& block) {
    auto n = Count("lines");
    if (!n) return std::unexpected(n.error());
    for (int k = 0; k < *n; ++k) {
      auto l = Next(fmt::format("line {} of {}", k, *n));
      if (!l) return std::unexpected(l.error());
      const std::string field = fmt::format("line[{}]", k);
      auto a = Index(*l, 0, block.n_points, block.base, field);
      if (!a) return std::unexpected(a.error());
      auto b = Index(*l, 1, block.n_points, block.base, field);
      if (!b) return std::unexpected(b.error());
      ModelLine ml{*a, *b, "", {}};
      if (auto ok = Params(*l, 2, field, ml.name, ml.lod); !ok) return std::unexpected(ok.error());
      model.lines.push_back(ml);
      block.line_points.emplace_back(*a, *b);
    }
    block.n_lines = *n;
    block.line_base = static_cast<int>(model.lines.size()) - *n;
    return {};
  }

  std::expected<void, InputError> ParseFacesFromLines(LineModel& model, Block& block) {
    auto n_faces = Count("faces from lines");
    if (!n_faces) return std::unexpected(n_faces.error());
    for (int k = 0; k < *n_faces; ++k) {
      auto l = Next(fmt::format("face from lines {} of {}", k, *n_faces));
      if (!l) return std::unexpected(l.error());
      const std::string field = fmt::format("face_from_lines[{}]", k);
      auto n = Int(*l, 0, field);
      if (!n) return std::unexpected(n.error());
      if (*n < 3) return Err(*l, l->tokens[0], field, fmt::format("a face needs at least 3 lines (got {})", *n));
      std::vector<std::pair<int, int>> edges;
      for (int e = 0; e < *n; ++e) {
        auto li = Index(*l, 1 + e, block.n_lines, 0, field);
        if (!li) return std::unexpected(li.error());
        edges.push_back(block.line_points[*li]);
        block.lines_in_faces.insert(block.line_base + *li);
      }
      ModelFace face;
      face.points = ChainEdges(edges);
      if (auto ok = Params(*l, 1 + *n, field, face.name, face.lod); !ok) return std::unexpected(ok.error());
      model.faces.push_back(face);
    }
    return {};
  }

  std::expected<void, InputError> ParseFacesFromPoints(LineModel& model, const Block& block) {
    auto n_faces = Count("faces from points");
    if (!n_faces) return std::unexpected(n_faces.error());
    for (int k = 0; k < *n_faces; ++k) {
      auto l = Next(fmt::format("face from points {} of {}", k, *n_faces));
      if (!l) return std::unexpected(l.error());
      const std::string field = fmt::format("face[{}]", k);
      auto n = Int(*l, 0, field);
      if (!n) return std::unexpected(n.error());
      if (*n < 3) return Err(*l, l->tokens[0], field, fmt::format("a face needs at least 3 points (got {})", *n));
      ModelFace face;
      for (int e = 0; e < *n; ++e) {
        auto pi = Index(*l, 1 + e, block.n_points, block.base, field);
        if (!pi) return std::unexpected(pi.error());
        face.points.push_back(*pi);
      }
      if (auto ok = Params(*l, 1 + *n, field, face.name, face.lod); !ok) return std::unexpected(ok.error());
      model.faces.push_back(face);
    }
    return {};
  }

  std::expected<void, InputError> ParseCylinders(LineModel& model, const Block& block) {
    auto n_cyl = Count("cylinders");
    if (!n_cyl) return std::unexpected(n_cyl.error());
    for (int k = 0; k < *n_cyl; ++k) {
      auto l = Next(fmt::format("cylinder {} of {}", k, *n_cyl));
      if (!l) return std::unexpected(l.error());
      const std::string field = fmt::format("cylinder[{}]", k);
      ModelCylinder c;
      auto a = Index(*l, 0, block.n_points, block.base, field);
      if (!a) return std::unexpected(a.error());
      auto b = Index(*l, 1, block.n_points, block.base, field);
      if (!b) return std::unexpected(b.error());
      auto r = Number(*l, 2, field + ".radius");
      if (!r) return std::unexpected(r.error());
      if (!(*r > 0)) return Err(*l, l->tokens[2], field + ".radius", "must be positive");
      c.p1 = *a, c.p2 = *b, c.radius_m = *r;
      if (auto ok = Params(*l, 3, field, c.name, c.lod); !ok) return std::unexpected(ok.error());
      model.cylinders.push_back(c);
    }
    return {};
  }

  std::expected<void, InputError> ParseCircles(LineModel& model, const Block& block) {
    auto n_circ = Count("circles");
    if (!n_circ) return std::unexpected(n_circ.error());
    for (int k = 0; k < *n_circ; ++k) {
      auto l = Next(fmt::format("circle {} of {}", k, *n_circ));
      if (!l) return std::unexpected(l.error());
      const std::string field = fmt::format("circle[{}]", k);
      ModelCircle c;
      auto r = Number(*l, 0, field + ".radius");
      if (!r) return std::unexpected(r.error());
      if (!(*r > 0)) return Err(*l, l->tokens[0], field + ".radius", "must be positive");
      int idx[3];
      for (int e = 0; e < 3; ++e) {
        auto pi = Index(*l, 1 + e, block.n_points, block.base, field);
        if (!pi) return std::unexpected(pi.error());
        idx[e] = *pi;
      }
      c.radius_m = *r, c.center = idx[0], c.p1 = idx[1], c.p2 = idx[2];
      if (auto ok = Params(*l, 4, field, c.name, c.lod); !ok) return std::unexpected(ok.error());
      model.circles.push_back(c);
    }
    return {};
  }

  std::unexpected<InputError> Err(const Line& l, const Token& t, std::string field, std::string msg) const {
    return std::unexpected(InputError{file_, l.number, t.column, std::move(field), std::move(msg)});
  }

  std::expected<Line, InputError> Next(const std::string& what) {
    if (index_ >= lines_.size()) {
      const int last = lines_.empty() ? 0 : lines_.back().number;
      return std::unexpected(InputError{file_, last, 0, "", "file ends before " + what});
    }
    return lines_[index_++];
  }

  std::expected<double, InputError> Number(const Line& l, std::size_t i, const std::string& field) const {
    if (i >= l.tokens.size()) {
      return Err(l, l.tokens.back(), field, fmt::format("expected a number after column {}", l.tokens.back().column));
    }
    const std::string& s = l.tokens[i].text;
    double v = 0;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size())
      return Err(l, l.tokens[i], field, "'" + s + "' is not a number");
    if (!std::isfinite(v)) return Err(l, l.tokens[i], field, "'" + s + "' is not finite");
    return v;
  }

  std::expected<int, InputError> Int(const Line& l, std::size_t i, const std::string& field) const {
    if (i >= l.tokens.size()) return Err(l, l.tokens.back(), field, "expected an integer");
    const std::string& s = l.tokens[i].text;
    int v = 0;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size())
      return Err(l, l.tokens[i], field, "'" + s + "' is not an integer");
    return v;
  }

  std::expected<int, InputError> Count(const std::string& block) {
    auto l = Next("the " + block + " count");
    if (!l) return std::unexpected(l.error());
    auto n = Int(*l, 0, block);
    if (!n) return std::unexpected(n.error());
    if (*n < 0 || *n > 1000000) return Err(*l, l->tokens[0], block, fmt::format("count {} is out of range", *n));
    return *n;
  }

  std::expected<int, InputError> Index(const Line& l, std::size_t i, int count, int base,
                                       const std::string& field) const {
    auto v = Int(l, i, field);
    if (!v) return v;
    if (*v < 0 || *v >= count) {
      return Err(l, l.tokens[i], field, fmt::format("index {} is outside [0, {})", *v, count));
    }
    return base + *v;
  }

  std::expected<void, InputError> Params(const Line& l, std::size_t from, const std::string& field, std::string& name,
                                         LodSettings& lod) const {
    for (std::size_t i = from; i < l.tokens.size(); ++i) {
      const Token& t = l.tokens[i];
      const auto eq = t.text.find('=');
      if (eq == std::string::npos) break;  // the rest of the line is a comment
      const std::string key = t.text.substr(0, eq);
      std::string value = t.text.substr(eq + 1);
      if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
      if (key == "name") {
        name = value;
      } else if (key == "useLod") {
        if (value == "true" || value == "1") {
          lod.use_lod = true;
        } else if (value == "false" || value == "0") {
          lod.use_lod = false;
        } else {
          return Err(l, t, field + ".useLod", "'" + value + "' is not true/false");
        }
      } else if (key == "minLineLengthThreshold" || key == "minPolygonAreaThreshold") {
        double v = 0;
        auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
        if (ec != std::errc() || ptr != value.data() + value.size() || !std::isfinite(v) || v < 0) {
          return Err(l, t, field + "." + key, "'" + value + "' is not a non-negative number");
        }
        (key == "minLineLengthThreshold" ? lod.min_line_length_threshold : lod.min_polygon_area_threshold) = v;
      } else {
        break;  // an unknown key=value starts a comment, as ViSP ignores it
      }
    }
    return {};
  }

  static std::vector<int> ChainEdges(const std::vector<std::pair<int, int>>& edges) {
    std::vector<int> poly{edges[0].first, edges[0].second};
    std::vector<bool> used(edges.size(), false);
    used[0] = true;
    for (std::size_t step = 1; step + 1 < edges.size(); ++step) {
      bool found = false;
      for (std::size_t e = 0; e < edges.size() && !found; ++e) {
        if (used[e]) continue;
        if (edges[e].first == poly.back())
          poly.push_back(edges[e].second), used[e] = found = true;
        else if (edges[e].second == poly.back())
          poly.push_back(edges[e].first), used[e] = found = true;
      }
      if (!found) {  // not a closed chain: fall back to each line's first point (ViSP's rule)
        poly.clear();
        for (const auto& e : edges) poly.push_back(e.first);
        return poly;
      }
    }
    return poly;
  }

  // load(...)'s t=[x;y;z] or tu=[a;b;c] (angles may carry deg or rad), if present.
  std::expected<void, InputError> LoadVector(const Line& l, const std::string& inner, const std::string& key,
                                             core::Vec3& out, bool angles) const {
    const Token& at = l.tokens[0];
    const auto k = inner.find(key + "=[");
    if (k == std::string::npos) return {};
    const auto end = inner.find(']', k);
    if (end == std::string::npos) return Err(l, at, "load." + key, "missing ']'");
    std::string body = inner.substr(k + key.size() + 2, end - k - key.size() - 2);
    int c = 0;
    std::size_t pos = 0;
    while (c < 3) {
      const auto semi = body.find(';', pos);
      std::string v = body.substr(pos, semi == std::string::npos ? std::string::npos : semi - pos);
      double scale = 1.0;
      if (angles && v.find("deg") != std::string::npos) scale = M_PI / 180.0, v = v.substr(0, v.find("deg"));
      if (angles && v.find("rad") != std::string::npos) v = v.substr(0, v.find("rad"));
      while (!v.empty() && std::isspace(static_cast<unsigned char>(v.front()))) v.erase(v.begin());
      while (!v.empty() && std::isspace(static_cast<unsigned char>(v.back()))) v.pop_back();
      double x = 0;
      auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      if (ec != std::errc() || ptr != v.data() + v.size() || !std::isfinite(x)) {
        return Err(l, at, "load." + key, "'" + v + "' is not a number");
      }
      out[c++] = x * scale;
      if (semi == std::string::npos) break;
      pos = semi + 1;
    }
    if (c != 3) return Err(l, at, "load." + key, "needs 3 values separated by ';'");
    return {};
  }

  std::expected<void, InputError> ParseLoad(const Line& l, LineModel& model) {
    const std::string& s = l.text;
    const auto open = s.find('('), close = s.rfind(')');
    const Token& at = l.tokens[0];
    if (open == std::string::npos || close == std::string::npos || close < open) {
      return Err(l, at, "load", "expected load(\"file.cao\", t=[x;y;z], tu=[a;b;c])");
    }
    const std::string inner = s.substr(open + 1, close - open - 1);
    const auto q1 = inner.find('"'), q2 = inner.find('"', q1 + 1);
    if (q1 == std::string::npos || q2 == std::string::npos) return Err(l, at, "load", "the file name must be quoted");
    const std::filesystem::path rel = inner.substr(q1 + 1, q2 - q1 - 1);
    core::Vec3 t = core::Vec3::Zero(), tu = core::Vec3::Zero();
    if (auto ok = LoadVector(l, inner, "tu", tu, true); !ok) return ok;
    if (auto ok = LoadVector(l, inner, "t", t, false); !ok) return ok;
    const std::filesystem::path path = rel.is_absolute() ? rel : file_.parent_path() / rel;
    std::error_code ec;  // a name too long or a file where a folder should be: an error, never a throw
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
    if (ec) return Err(l, at, "load", fmt::format("{}: {}", path.string(), ec.message()));
    for (const auto& p : stack_) {
      if (p == canonical) return Err(l, at, "load", "cyclic include of " + path.string());
    }
    if (++budget_->files > kMaxIncludedFiles)
      return Err(l, at, "load", fmt::format("over {} included files in one model", kMaxIncludedFiles));
    auto text = core::ReadTextFile(path);
    if (!text) return Err(l, at, "load", text.error());
    if ((budget_->bytes += text->size()) > kMaxIncludedBytes)
      return Err(l, at, "load", fmt::format("the included files pass {} MiB in one model", kMaxIncludedBytes >> 20));
    std::vector<std::filesystem::path> stack = stack_;
    stack.push_back(canonical);
    CaoParser child(*text, path, stack, budget_);
    auto sub = child.Parse();
    if (!sub) return std::unexpected(sub.error());
    model.Append(*sub, core::SE3::FromThetaU(t, tu));
    return {};
  }

  std::filesystem::path file_;
  std::vector<std::filesystem::path> stack_;
  std::shared_ptr<IncludeBudget> budget_;
  std::vector<Line> lines_;
  std::size_t index_ = 0;
  int version_ = 1;
};

std::string ParamText(const std::string& name, const LodSettings& lod) {
  std::string s;
  if (!name.empty()) s += fmt::format(" name=\"{}\"", name);
  if (lod.use_lod) s += fmt::format(" useLod={}", *lod.use_lod ? "true" : "false");
  if (lod.min_line_length_threshold)
    s += fmt::format(" minLineLengthThreshold={:.17g}", *lod.min_line_length_threshold);
  if (lod.min_polygon_area_threshold)
    s += fmt::format(" minPolygonAreaThreshold={:.17g}", *lod.min_polygon_area_threshold);
  return s;
}

}  // namespace

std::expected<LineModel, InputError> ParseCao(std::string_view text, const std::filesystem::path& name) {
  std::error_code ec;  // an unresolvable name keeps its lexical form: it only seeds the cycle check
  std::filesystem::path canonical = std::filesystem::weakly_canonical(name, ec);
  if (ec) canonical = name.lexically_normal();
  CaoParser parser(text, name, {canonical});
  return parser.Parse();
}

std::expected<LineModel, InputError> ReadCao(const std::filesystem::path& path) {
  auto text = core::ReadTextFile(path);
  if (!text) return std::unexpected(InputError{path, 0, 0, "", core::WithoutFilePrefix(text.error(), path)});
  return ParseCao(*text, path);
}

std::string FormatCao(const LineModel& m) {
  std::string s = "V1\n# 3D points\n" + fmt::format("{}\n", m.points.size());
  for (const auto& p : m.points) s += fmt::format("{:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
  s += fmt::format("# 3D lines\n{}\n", m.lines.size());
  for (const auto& l : m.lines) s += fmt::format("{} {}{}\n", l.p1, l.p2, ParamText(l.name, l.lod));
  s += "# Faces from 3D lines\n0\n";
  s += fmt::format("# Faces from 3D points\n{}\n", m.faces.size());
  for (const auto& f : m.faces) {
    s += fmt::format("{}", f.points.size());
    for (int p : f.points) s += fmt::format(" {}", p);
    s += ParamText(f.name, f.lod) + "\n";
  }
  s += fmt::format("# 3D cylinders\n{}\n", m.cylinders.size());
  for (const auto& c : m.cylinders)
    s += fmt::format("{} {} {:.17g}{}\n", c.p1, c.p2, c.radius_m, ParamText(c.name, c.lod));
  s += fmt::format("# 3D circles\n{}\n", m.circles.size());
  for (const auto& c : m.circles) {
    s += fmt::format("{:.17g} {} {} {}{}\n", c.radius_m, c.center, c.p1, c.p2, ParamText(c.name, c.lod));
  }
  return s;
}

std::expected<void, std::string> WriteCao(const std::filesystem::path& path, const LineModel& model) {
  return core::WriteFileAtomically(path, FormatCao(model));
}

}  // namespace homing::models
