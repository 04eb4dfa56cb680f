// .cao reader/writer: the full syntax, round trips, includes with transforms, and
// malformed files that must fail with file, line, column and field.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "homing/core/atomic_file.hpp"
#include "homing/models/cao_io.hpp"

#include "test_dir.hpp"

namespace homing::models {
namespace {

std::filesystem::path CaoTemp(const std::string& name) {
  static const testutil::TestDir dir("cao");  // removed when the test process exits
  return dir / name;
}

constexpr const char* kFull = R"(V1
# every block, with parameters and trailing comments
6  # points
0 0 0
0.1 0 0
0.1 0.1 0   // a comment after the numbers
0 0.1 0
0 0 0.2
0.05 0.05 0.2
4   # lines
0 1 name="edge a" useLod=true minLineLengthThreshold=12.5
1 2
2 3
3 0
1
4 0 1 2 3 name=bottom_from_lines
1
3 0 1 4 name=side useLod=false minPolygonAreaThreshold=300
1
4 5 0.01 name=mast
1
0.03 5 4 3 name=rim
)";

TEST(Cao, ParsesEveryBlockAndParameter) {
  const auto m = ParseCao(kFull, "full.cao");
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_EQ(m->points.size(), 6u);
  // The four lines bound the face from lines: they become its edges, not standalone lines.
  EXPECT_EQ(m->lines.size(), 0u);
  ASSERT_EQ(m->faces.size(), 2u);
  EXPECT_EQ(m->faces[0].points, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(m->faces[0].name, "bottom_from_lines");
  EXPECT_EQ(m->faces[1].name, "side");
  EXPECT_EQ(m->faces[1].lod.use_lod, false);
  EXPECT_DOUBLE_EQ(*m->faces[1].lod.min_polygon_area_threshold, 300.0);
  ASSERT_EQ(m->cylinders.size(), 1u);
  EXPECT_DOUBLE_EQ(m->cylinders[0].radius_m, 0.01);
  EXPECT_EQ(m->cylinders[0].name, "mast");
  ASSERT_EQ(m->circles.size(), 1u);
  EXPECT_EQ(m->circles[0].center, 5);
  EXPECT_EQ(m->circles[0].name, "rim");
  EXPECT_EQ(m->Segments().size(), 4u + 2u);  // the square and the triangle, which share edge 0-1
}

TEST(Cao, StandaloneLinesKeepTheirParameters) {
  const auto m = ParseCao("V1\n2\n0 0 0\n1 0 0\n1\n0 1 name=\"a line\" useLod=1 minLineLengthThreshold=7\n0\n0\n0\n0\n",
                          "lines.cao");
  ASSERT_TRUE(m) << m.error().ToString();
  ASSERT_EQ(m->lines.size(), 1u);
  EXPECT_EQ(m->lines[0].name, "a line");
  EXPECT_EQ(m->lines[0].lod.use_lod, true);
  EXPECT_DOUBLE_EQ(*m->lines[0].lod.min_line_length_threshold, 7.0);
}

TEST(Cao, RoundTripIsExact) {
  const auto m = ParseCao(kFull, "full.cao");
  ASSERT_TRUE(m);
  const auto again = ParseCao(FormatCao(*m), "again.cao");
  ASSERT_TRUE(again) << again.error().ToString();
  EXPECT_EQ(FormatCao(*again), FormatCao(*m));
  EXPECT_EQ(again->points, m->points);
}

TEST(Cao, IncludesApplyTheirTransform) {
  const auto part = CaoTemp("part.cao");
  ASSERT_TRUE(core::WriteFileAtomically(part, "V1\n2\n1 0 0\n0 1 0\n1\n0 1\n0\n0\n0\n0\n"));
  const auto top = CaoTemp("top.cao");
  ASSERT_TRUE(core::WriteFileAtomically(
      top, "V1\nload(\"part.cao\", t=[0.5; 0; 0], tu=[0; 0; 90deg])\nload(\"part.cao\")\n1\n0 0 3\n0\n0\n0\n0\n0\n"));
  const auto m = ReadCao(top);
  ASSERT_TRUE(m) << m.error().ToString();
  ASSERT_EQ(m->points.size(), 5u);
  // Rz(90 deg) (1,0,0) + (0.5,0,0) = (0.5,1,0).
  EXPECT_NEAR((m->points[0] - core::Vec3(0.5, 1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m->points[1] - core::Vec3(-0.5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m->points[2] - core::Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m->points[4] - core::Vec3(0, 0, 3)).norm(), 0.0, 1e-12);
  ASSERT_EQ(m->lines.size(), 2u);
  EXPECT_EQ(m->lines[1].p1, 2);
}

TEST(Cao, CyclicIncludeIsAnError) {
  const auto a = CaoTemp("a.cao"), b = CaoTemp("b.cao");
  ASSERT_TRUE(core::WriteFileAtomically(a, "V1\nload(\"b.cao\")\n0\n0\n0\n0\n"));
  ASSERT_TRUE(core::WriteFileAtomically(b, "V1\nload(\"a.cao\")\n0\n0\n0\n0\n"));
  const auto m = ReadCao(a);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("cyclic"), std::string::npos);
}

struct Bad {
  const char* text;
  int line;
  int column;
  const char* field;
  const char* message;
};

TEST(Cao, MalformedFilesNameLineColumnAndField) {
  const Bad cases[] = {
      {"V3\n", 1, 1, "header", "V1 or V2"},
      {"V1\n2\n0 0 0\n", 3, 0, "", "file ends before point 1 of 2"},
      {"V1\n1\n0 nan 0\n0\n0\n0\n", 3, 3, "point[0]", "not finite"},
      {"V1\n1\n0 0 x\n0\n0\n0\n", 3, 5, "point[0]", "not a number"},
      {"V1\n2\n0 0 0\n1 1 1\n1\n0 2\n0\n0\n", 6, 3, "line[0]", "index 2 is outside [0, 2)"},
      {"V1\n3\n0 0 0\n1 0 0\n0 1 0\n0\n0\n1\n3 0 1 -1\n", 9, 7, "face[0]", "outside"},
      {"V1\n3\n0 0 0\n1 0 0\n0 1 0\n0\n0\n1\n2 0 1\n", 9, 1, "face[0]", "at least 3 points"},
      {"V1\n2\n0 0 0\n0 0 1\n0\n0\n0\n1\n0 1 -0.5\n", 9, 5, "cylinder[0].radius", "positive"},
      {"V1\n-4\n", 2, 1, "points", "out of range"},
      {"V1\n1\n0 0 0\n1\n0 0 useLod=maybe\n0\n0\n", 5, 5, "line[0].useLod", "true/false"},
      {"V1\nload(missing.cao)\n0\n0\n0\n0\n", 2, 1, "load", "quoted"},
      {"V1\n0\n0\n0\n0\n0\n0\nextra\n", 8, 1, "", "unexpected content"},
  };
  for (const Bad& c : cases) {
    const auto m = ParseCao(c.text, "bad.cao");
    ASSERT_FALSE(m) << c.text;
    EXPECT_EQ(m.error().line, c.line) << c.text << " -> " << m.error().ToString();
    EXPECT_EQ(m.error().column, c.column) << c.text << " -> " << m.error().ToString();
    EXPECT_EQ(m.error().field, c.field) << c.text << " -> " << m.error().ToString();
    EXPECT_NE(m.error().message.find(c.message), std::string::npos) << m.error().ToString();
    EXPECT_NE(m.error().ToString().find("bad.cao:"), std::string::npos);
  }
  EXPECT_FALSE(ReadCao(CaoTemp("nothing_here.cao")));
}

// cao_fuzz's finding: an include whose name the OS refuses (a component
// over 255 bytes; a regular file used as a folder) threw filesystem_error out of
// weakly_canonical and terminated the process. Now the load line's error.
TEST(Cao, IncludeWithAnUnresolvableNameIsAnError) {
  const auto holder = CaoTemp("holder.cao");
  ASSERT_TRUE(core::WriteFileAtomically(holder, "V1\n0\n0\n0\n0\n"));
  const std::string names[] = {std::string(5000, 'a'), holder.string() + "/inside.cao"};
  for (const std::string& name : names) {
    const auto m = ParseCao(fmt::format("V1\nload(\"{}\")\n0\n0\n0\n0\n", name), CaoTemp("top.cao"));
    ASSERT_FALSE(m) << name.substr(0, 80);
    EXPECT_EQ(m.error().line, 2) << m.error().ToString().substr(0, 200);
    EXPECT_EQ(m.error().field, "load");
  }
  // The top-level name too: too long to resolve, it still parses (the name only seeds the cycle check).
  std::string top(5000, 'b');
  top += ".cao";  // appended, not operator+: GCC 12 at -O3 warns falsely on that temporary
  EXPECT_TRUE(ParseCao("V1\n0\n0\n0\n0\n", top));
}

TEST(Cao, WindowsLineEndings) {
  const auto m = ParseCao("V1\r\n1\r\n0 0 0\r\n0\r\n0\r\n0\r\n0\r\n0\r\n", "crlf.cao");
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_EQ(m->points.size(), 1u);
}

}  // namespace
}  // namespace homing::models
