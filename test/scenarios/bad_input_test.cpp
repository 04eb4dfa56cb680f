// The bad-input classes, each closed where inputs are read (not per instance):
// bounded reads of regular files only, a .cao line of any whitespace, a budget for
// .cao includes, YAML that yaml-cpp would silently misread (a second document, an
// indented first key, duplicate or non-scalar keys, deep nesting), user text quoted
// escaped and truncated, and the messages of failed writes.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <fstream>

#include "homing/core/atomic_file.hpp"
#include "homing/core/input_error.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/scenarios/image_files.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "test_dir.hpp"
#include "text_file.hpp"
#include "validate_file.hpp"

namespace homing {
namespace {

using testutil::Write;

// a + b + c by appends (GCC 12's -Wrestrict misfires on operator+ chains of temporaries).
std::string Cat(std::string a, const std::string& b, const std::string& c = "") {
  a.append(b);
  a.append(c);
  return a;
}

TEST(BadInput, OnlyBoundedRegularFilesAreRead) {
  testutil::TestDir dir("bad_files");
  ::mkfifo((dir / "fifo.yaml").c_str(), 0600);
  std::filesystem::create_directory(dir / "folder.yaml");
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::filesystem::path& p : {std::filesystem::path("/dev/zero"), dir / "fifo.yaml", dir / "folder.yaml"}) {
    const auto text = core::ReadTextFile(p);
    ASSERT_FALSE(text) << p;
    const auto s = scenarios::LoadScenario(p);
    ASSERT_FALSE(s) << p;
    EXPECT_EQ(s.error().file, p);
    EXPECT_EQ(s.error().message.find(p.string()), std::string::npos) << "the file named twice: " << s.error().message;
    EXPECT_FALSE(models::ReadCao(p)) << p;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));  // no hang, no unbounded read
  Write(dir / "big.txt", std::string(2048, 'x'));
  const auto big = core::ReadTextFile(dir / "big.txt", 1024);
  ASSERT_FALSE(big);
  EXPECT_NE(big.error().find("over the limit"), std::string::npos) << big.error();
}

TEST(BadInput, CaoLinesOfAnyWhitespaceAndIncludeBombs) {
  for (const char* ws : {"\v", "\f", "\r", " \v\f\t "}) {
    const auto m = models::ParseCao(Cat("V1\n", ws, "\n"), "ws.cao");
    EXPECT_FALSE(m);  // ends before the points count: an error, not a crash
  }
  // Nine files, each loading the next four times: 4^8 loads unbounded.
  testutil::TestDir dir("bad_cao");
  for (int k = 0; k < 9; ++k) {
    std::string text = "V1\n";
    if (k < 8)
      for (int r = 0; r < 4; ++r) text += Cat("load(\"f", std::to_string(k + 1), ".cao\", t=[0;0;0], tu=[0;0;0])\n");
    text +=
        "# 3D Points\n1\n0 0 0\n# 3D Lines\n0\n# Faces from 3D lines\n0\n# Faces from 3D points\n0\n"
        "# 3D cylinders\n0\n# 3D circles\n0\n";
    Write(dir / Cat("f", std::to_string(k), ".cao"), text);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto m = models::ReadCao(dir / "f0.cao");
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("included files"), std::string::npos) << m.error().ToString();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

TEST(BadInput, YamlThatYamlCppWouldMisreadIsAnErrorAtItsLine) {
  testutil::TestDir dir("bad_yaml");
  struct Case {
    std::string text, message;
    int line;
  };
  const std::vector<Case> cases{
      {"kind: open_loop\n---\nname: x\n", "second YAML document", 2},
      {"  kind: open_loop\nname: x\n", "first key is indented", 1},
      {"kind: open_loop\nname: a\nname: b\n", "duplicate key 'name' (first at line 2)", 3},
      {"kind: open_loop\n[1]: 2\n", "a key must be a name", 2},
      {Cat("kind: open_loop\nx: ", std::string(100, '['), "\n"), "nested deeper", 2},
      {Cat("kind: open_loop\n", std::string(300, '-'), " a\n"), "over 200 columns", 2},
  };
  for (const Case& k : cases) {
    Write(dir / "s.yaml", k.text);
    const auto s = scenarios::LoadScenario(dir / "s.yaml");
    ASSERT_FALSE(s) << k.text;
    EXPECT_EQ(s.error().line, k.line) << s.error().ToString();
    EXPECT_NE(s.error().message.find(k.message), std::string::npos) << s.error().ToString();
  }
}

// Numbers out of any sane range are errors at their own line (they ran before: endless
// runs, negative noise), and a config's cross-field check points at its field, not `kind`.
TEST(BadInput, AbsurdNumbersAreErrorsAtTheirField) {
  testutil::TestDir dir("bad_numbers");
  struct Case {
    std::string text, field;
    int line;
  };
  const std::vector<Case> cases{
      {"kind: open_loop\nrender: {read_noise_electrons: -8}\n", "render.read_noise_electrons", 2},
      {"kind: open_loop\nrate_hz: 1e308\n", "rate_hz", 2},
      {"kind: open_loop\nspeed_m_s: 1e-300\n", "speed_m_s", 2},
      {"kind: open_loop\nlighting:\n  - {at_s: 0, sun_direction: [0, 0, 1], sun_irradiance: -5}\n",
       "lighting[0].sun_irradiance", 3},
      {"kind: open_loop\ntrajectory:\n  approach_angle_deg: 1e9\n", "trajectory.approach_angle_deg", 3},
      {"kind: open_loop\nrender: {distortion: {k1: 1e300}}\n", "render.distortion.k1", 2},
      {"kind: closed_loop\nmax_time_s: 1e300\n", "max_time_s", 2},
      {"kind: translation_sweep\nresolution_px: 1e-300\n", "resolution_px", 2},
      {"kind: open_loop\nconfiguration: C7\n", "configuration", 2},
  };
  for (const Case& k : cases) {
    Write(dir / "s.yaml", k.text);
    const auto s = scenarios::LoadScenario(dir / "s.yaml");
    ASSERT_FALSE(s) << k.text;
    EXPECT_EQ(s.error().field, k.field) << s.error().ToString();
    EXPECT_EQ(s.error().line, k.line) << s.error().ToString();
  }
}

// A frame pattern is one integer conversion of at most 12 digits: img%999999999d.png
// asked fmt for a gigabyte-wide field.
TEST(BadInput, FramePatternsAreBounded) {
  EXPECT_EQ(scenarios::FrameFile("img%04d.png", 7), "img0007.png");
  EXPECT_EQ(scenarios::FrameFile("a%%b%d.pgm", 3), "a%b3.pgm");
  for (const char* bad : {"img%999999999d.png", "img%13d.png", "img%s.png", "img%d%d.png", "img%", "img.png"})
    EXPECT_EQ(scenarios::FrameFile(bad, 1), "") << bad;
}

// A PGM header claiming 100000 x 100000 pixels made OpenCV throw out of imread (exit 5).
TEST(BadInput, AnImageHeaderTooLargeIsAnError) {
  testutil::TestDir dir("bad_image");
  std::string pgm = "P5\n100000 100000\n255\n";  // appended to: GCC 12 warns falsely on literal + string
  pgm.append(64, 'x');
  Write(dir / "huge.pgm", pgm);
  const auto image = scenarios::ReadImage(dir / "huge.pgm");
  ASSERT_FALSE(image);
  EXPECT_NE(image.error().find("huge.pgm"), std::string::npos) << image.error();
  EXPECT_FALSE(scenarios::ReadImage(dir.path()));  // a folder
}

TEST(BadInput, UserTextIsQuotedEscapedAndTruncated) {
  EXPECT_EQ(core::ShownInput("a\x1b[31m\n\x07"), "a\\x1b[31m\\n\\x07");
  const std::string shown = core::ShownInput(std::string(10'000'000, 'x'));
  EXPECT_LT(shown.size(), 100u);
  EXPECT_NE(shown.find("(10000000 bytes)"), std::string::npos);
  testutil::TestDir dir("bad_text");
  Write(dir / "s.yaml", "kind: open_loop\nseed: \"\x1b]0;title\x07\"\n");
  const auto s = scenarios::LoadScenario(dir / "s.yaml");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message.find('\x1b'), std::string::npos) << s.error().message;
}

TEST(BadInput, AFailedRenameSaysWhy) {
  testutil::TestDir dir("bad_rename");
  std::filesystem::create_directories(dir / "taken/inside");  // a non-empty folder where the file goes
  const auto ok = core::WriteFileAtomically(dir / "taken", "x");
  ASSERT_FALSE(ok);
  EXPECT_EQ(ok.error().find("Success"), std::string::npos) << ok.error();
  EXPECT_NE(ok.error().find("cannot rename into place"), std::string::npos) << ok.error();
}

TEST(BadInput, ValidateKnowsEveryInputFile) {
  const std::string src = HOMING_SOURCE_DIR;
  for (const char* f : {"/scenarios/rendezvous/nominal.yaml", "/scenarios/campaigns/nominal_random.yaml",
                        "/scenarios/rendezvous/lab_cahvor.cahvor", "/models/data/mockup_far.cao"}) {
    const auto what = app::ValidateFile(src + f);
    EXPECT_TRUE(what) << f << ": " << (what ? "" : what.error().front().ToString());
  }
}

}  // namespace
}  // namespace homing
