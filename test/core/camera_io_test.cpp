// Camera files: round trips through every format, and clear errors for bad files.
#include <gtest/gtest.h>

#include <fstream>

#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_io.hpp"

#include "test_dir.hpp"
#include "text_file.hpp"

namespace homing::core {
namespace {

std::filesystem::path Temp(const std::string& name) {
  static const testutil::TestDir dir("io");  // removed when the test process exits
  return dir / name;
}

void WriteText(const std::filesystem::path& p, const std::string& s) { ASSERT_TRUE(WriteFileAtomically(p, s)); }

PinholeCamera FilePinhole() {
  PinholeCamera c;
  c.width_px = 752;
  c.height_px = 480;
  c.fx = 612.5;
  c.fy = 611.75;
  c.cx = 377.25;
  c.cy = 239.125;
  c.distortion = Distortion{-0.3, 0.11, 0.001, -0.002, -0.02, 0, 0, 0};
  return c;
}

void ExpectSameCamera(const PinholeCamera& a, const PinholeCamera& b) {
  EXPECT_EQ(a.width_px, b.width_px);
  EXPECT_EQ(a.height_px, b.height_px);
  EXPECT_DOUBLE_EQ(a.fx, b.fx);
  EXPECT_DOUBLE_EQ(a.fy, b.fy);
  EXPECT_DOUBLE_EQ(a.cx, b.cx);
  EXPECT_DOUBLE_EQ(a.cy, b.cy);
  for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(a.distortion.ToArray()[i], b.distortion.ToArray()[i]);
}

TEST(CameraIo, OpenCvYamlAndXmlRoundTrip) {
  for (const char* name : {"cam.yaml", "cam.xml"}) {
    const auto path = Temp(name);
    ASSERT_TRUE(WriteOpenCvCalibration(path, FilePinhole()));
    const auto back = ReadPinholeCamera(path);
    ASSERT_TRUE(back) << back.error().ToString();
    ExpectSameCamera(*back, FilePinhole());
  }
}

TEST(CameraIo, ReadsOpenCvSampleAndRosCameraInfo) {
  const auto cv_path = Temp("opencv_sample.yml");
  WriteText(cv_path,
            "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
            "   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 501., 240., 0., 0., 1. ]\n"
            "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
            "   data: [ -0.1, 0.01, 0., 0., 0. ]\n");
  const auto cam = ReadOpenCvCalibration(cv_path);
  ASSERT_TRUE(cam) << cam.error().ToString();
  EXPECT_DOUBLE_EQ(cam->fy, 501.0);
  EXPECT_DOUBLE_EQ(cam->distortion.k1, -0.1);
  const auto ros_path = Temp("ros.yaml");
  WriteText(ros_path,
            "image_width: 1280\nimage_height: 1024\ncamera_name: narrow\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
            "  data: [1000.5, 0, 640.5, 0, 1001.5, 512.5, 0, 0, 1]\ndistortion_model: plumb_bob\n"
            "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.05, -0.01, 0.001, 0.002, 0]\n");
  const auto ros = ReadOpenCvCalibration(ros_path);
  ASSERT_TRUE(ros) << ros.error().ToString();
  EXPECT_DOUBLE_EQ(ros->fx, 1000.5);
  EXPECT_DOUBLE_EQ(ros->cy, 512.5);
  EXPECT_DOUBLE_EQ(ros->distortion.p2, 0.002);
}

TEST(CameraIo, OpenCvErrorsNameTheField) {
  const auto path = Temp("bad.yaml");
  WriteText(path,
            "%YAML:1.0\n---\nimage_width: 640\ncamera_matrix: !!opencv-matrix\n   rows: 2\n   cols: 2\n"
            "   dt: d\n   data: [ 1., 0., 0., 1. ]\n");
  const auto e = ReadOpenCvCalibration(path);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().field, "camera_matrix");
  EXPECT_NE(e.error().ToString().find("bad.yaml"), std::string::npos);
  const auto missing = ReadOpenCvCalibration(Temp("does_not_exist.yaml"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("does not exist"), std::string::npos);
  WriteText(path, "%YAML:1.0\n---\nimage_width: [unterminated\n");
  EXPECT_FALSE(ReadOpenCvCalibration(path));
}

TEST(CameraIo, JplModelsRoundTripExactly) {
  CahvoreCamera m;
  m.cahvor.cahv.width_px = 1024;
  m.cahvor.cahv.height_px = 1024;
  m.cahvor.cahv.C = Vec3(0.452, -0.125, -1.1);
  m.cahvor.cahv.A = Vec3(0.01, 0.9, 0.43).normalized();
  m.cahvor.cahv.H = Vec3(1200.5, 12.25, 330.125);
  m.cahvor.cahv.V = Vec3(-3.5, 400.25, 1210.75);
  m.cahvor.O = Vec3(0.012, 0.905, 0.425).normalized();
  m.cahvor.R = Vec3(1e-4, -0.0123, 0.0041);
  m.E = Vec3(0.001, -0.002, 0.0003);
  m.linearity = 0.37;
  for (const CahvModel& model : {CahvModel{m.cahvor.cahv}, CahvModel{m.cahvor}, CahvModel{m}}) {
    const auto path = Temp("model.cahvore");
    ASSERT_TRUE(WriteJplCameraModel(path, model));
    const auto back = ReadJplCameraModel(path);
    ASSERT_TRUE(back) << back.error().ToString();
    ASSERT_EQ(back->index(), model.index());
    EXPECT_EQ(FormatJplCameraModel(*back), FormatJplCameraModel(model));
  }
}

TEST(CameraIo, ReadsJplFileWithCovarianceBlockAndComments) {
  const std::string text =
      "# Camera model\nModel = CAHVOR = camera,cmod\n\nDimensions = 1024 1024\n\n"
      "C =  0.1 0.2 0.3\nA = 0 0 1 # the axis\nH = 1000 0 512\nV = 0 1000 512\nO = 0 0 1\nR = 0 -0.1 0.01\n\n"
      "S =\n 1 0 0\n 0 1 0\n\nHs = 1000\nHc = 512\nVs = 1000\nVc = 512\nTheta = -1.5707963\n";
  const auto m = ParseJplCameraModel(text, "test.cahvor");
  ASSERT_TRUE(m) << m.error().ToString();
  const auto& cahvor = std::get<CahvorCamera>(*m);
  EXPECT_EQ(cahvor.cahv.width_px, 1024);
  EXPECT_DOUBLE_EQ(cahvor.R.y(), -0.1);
}

TEST(CameraIo, JplErrorsNameLineAndField) {
  auto e = ParseJplCameraModel("C = 0 0 0\nA = 0 0 1\nH = 1 0 nan\nV = 0 1 0\n", "m.cahv");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().line, 3);
  EXPECT_EQ(e.error().field, "H");
  e = ParseJplCameraModel("C = 0 0 0\nA = 0 0 1\nH = 1 0\nV = 0 1 0\n", "m.cahv");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().line, 3);
  EXPECT_NE(e.error().message.find("3 numbers"), std::string::npos);
  e = ParseJplCameraModel("C = 0 0 0\nA = 0 0 1\nH = 1 0 0\n", "m.cahv");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().field, "V");
  e = ParseJplCameraModel("C = 0 0 0\nA = 0 0 2\nH = 1 0 0\nV = 0 1 0\n", "m.cahv");
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("unit"), std::string::npos);
  e = ParseJplCameraModel("C = 0 0 0\nA = 0 0 1\nH = 1 0 0\nV = 0 1 0\nO = 0 0 1\n", "m.cahvor");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().field, "R");
  e = ParseJplCameraModel("C = 0 0 0\nA = 0 0 1\nH = 1 0 0\nV = 0 1 0\nO = 0 0 1\nR = 0 0 0\nE = 0 0 0\nT = 7\n",
                          "m.cahvore");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().field, "T");
}

TEST(CameraIo, VispXmlRoundTripAndErrors) {
  PinholeCamera cam = FilePinhole();
  cam.distortion = Distortion{};
  cam.distortion.k1 = -0.17;
  const auto path = Temp("visp.xml");
  ASSERT_TRUE(WriteVispCameraXml(path, cam, "chaser"));
  const auto back = ReadVispCameraXml(path, "chaser");
  ASSERT_TRUE(back) << back.error().ToString();
  ExpectSameCamera(*back, cam);
  EXPECT_FALSE(WriteVispCameraXml(Temp("more.xml"), FilePinhole()));  // has k2, p1, ...
  EXPECT_FALSE(ReadVispCameraXml(path, "nobody"));
  WriteText(path,
            "<?xml version=\"1.0\"?>\n<root>\n  <camera>\n    <name>c</name>\n    <image_width>640</image_width>\n"
            "    <image_height>480</image_height>\n    <model>\n      <type>perspectiveProjWithoutDistortion</type>\n"
            "      <px>600</px>\n      <py>abc</py>\n      <u0>320</u0>\n      <v0>240</v0>\n    </model>\n"
            "  </camera>\n</root>\n");
  const auto bad = ReadVispCameraXml(path);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().field, "py");
  EXPECT_EQ(bad.error().line, 10);
  WriteText(path, "<root><camera><name>c</name>");
  EXPECT_FALSE(ReadVispCameraXml(path));
}

}  // namespace
}  // namespace homing::core

namespace homing::core {
namespace {

// camera_fuzz's first finding: OpenCV's readRaw throws on a matrix whose `data` is not a
// plain list (here a byte before its '['), outside the parse's try: it terminated the
// process. Now the file's error.
TEST(CameraIo, OpenCvNodeReadThatThrowsIsAnError) {
  const std::string bytes =
      testutil::Slurp(std::string(HOMING_SOURCE_DIR) + "/test/fuzz/corpus/camera/regression-readraw-on-map.in");
  ASSERT_GT(bytes.size(), 1u);
  const testutil::TestDir dir("camera_fuzz_regression");
  WriteText(dir / "camera.yaml", bytes.substr(1));  // the first byte chose the format: YAML
  const auto cam = ReadOpenCvCalibration(dir / "camera.yaml");
  ASSERT_FALSE(cam);
  EXPECT_NE(cam.error().message.find("parse error"), std::string::npos) << cam.error().ToString();
}

// camera_fuzz's second finding: rows x cols overflowed int in the size check.
TEST(CameraIo, HugeRowsTimesColsIsAnErrorNotAnOverflow) {
  const testutil::TestDir dir("camera_fuzz_overflow");
  WriteText(dir / "camera.yaml",
            "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 2147483647\n"
            "  data: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]\n");
  const auto cam = ReadOpenCvCalibration(dir / "camera.yaml");
  ASSERT_FALSE(cam);
  EXPECT_NE(cam.error().message.find("does not match"), std::string::npos) << cam.error().ToString();
}

// camera_fuzz's third finding: a NUL byte in an XML declaration sent
// OpenCV's XML parser past the buffer (SIGSEGV, no exception to catch). Now the file's error
// at the byte's line and column, for XML and YAML alike.
TEST(CameraIo, NulByteIsAnErrorAtItsLineAndColumn) {
  const testutil::TestDir dir("camera_fuzz_nul");
  for (const char* name : {"camera.xml", "camera.yaml"}) {
    WriteText(dir / name, std::string("<?xml version=\"1.0\"?>\n<?xml n=") + '\0' + "<opencv_storage>\n");
    const auto cam = ReadOpenCvCalibration(dir / name);
    ASSERT_FALSE(cam) << name;
    EXPECT_EQ(cam.error().line, 2) << cam.error().ToString();
    EXPECT_EQ(cam.error().column, 9) << cam.error().ToString();
    EXPECT_NE(cam.error().message.find("NUL"), std::string::npos) << cam.error().ToString();
  }
}

// camera_fuzz's fourth finding: an image side beyond int's range was converted before it
// was checked (undefined behaviour). Every format checks the side first.
TEST(CameraIo, AnImageSideBeyondRangeIsAnError) {
  const testutil::TestDir dir("camera_huge_side");
  WriteText(dir / "huge.cahvor",
            "Dimensions = 32077777777777777777777777 480\nC = 0 0 0\nA = 0 0 1\nH = 600 0 319.5\nV = 0 600 239.5\n"
            "O = 0 0 1\nR = 0 0 0\n");
  const auto jpl = ReadJplCameraModel(dir / "huge.cahvor");
  ASSERT_FALSE(jpl);
  EXPECT_EQ(jpl.error().field, "Dimensions");
  EXPECT_EQ(jpl.error().line, 1);
  WriteText(dir / "huge.yaml",
            "image_width: 99999999999\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, dt: d,\n"
            "  data: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]}\n");
  const auto yaml = ReadOpenCvCalibration(dir / "huge.yaml");
  ASSERT_FALSE(yaml);
  EXPECT_EQ(yaml.error().field, "image_width");
  WriteText(dir / "text.yaml",
            "image_width: abc\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, dt: d,\n"
            "  data: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]}\n");
  const auto text = ReadOpenCvCalibration(dir / "text.yaml");
  ASSERT_FALSE(text);
  EXPECT_EQ(text.error().field, "image_width");
  WriteText(dir / "huge.xml",
            "<?xml version=\"1.0\"?>\n<root><camera><name>c</name><image_width>1e30</image_width>"
            "<image_height>480</image_height><model><type>perspectiveProjWithoutDistortion</type><px>600</px>"
            "<py>600</py><u0>320</u0><v0>240</v0></model></camera></root>\n");
  const auto xml = ReadVispCameraXml(dir / "huge.xml", "c", false);
  ASSERT_FALSE(xml);
  EXPECT_EQ(xml.error().field, "image_width");
}

// The same class as cao_fuzz's finding: a name too long for the OS is an error, not a throw.
TEST(CameraIo, NameTooLongIsAnErrorNotAnException) {
  std::string name(5000, 'c');
  name += ".yaml";  // appended, not operator+: GCC 12 at -O3 warns falsely on that temporary
  const auto cam = ReadOpenCvCalibration(Temp(name));
  ASSERT_FALSE(cam);
  EXPECT_FALSE(cam.error().message.empty());
}

}  // namespace
}  // namespace homing::core
