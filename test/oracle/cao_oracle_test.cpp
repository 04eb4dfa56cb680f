// .cao models loaded by homing give the same geometry as ViSP's own loader
// (vpMbEdgeTracker::loadModel) on ViSP's models, including includes with load(...).
#include <gtest/gtest.h>

#include <filesystem>

#include "homing/models/cao_io.hpp"
#include "homing/visp/oracle.hpp"

namespace {

using homing::models::LineModel;

// True if b is a cyclic rotation of a (ViSP may start a polygon at another corner).
bool SameCycle(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double tol) {
  if (a.size() != b.size()) return false;
  for (std::size_t shift = 0; shift < a.size(); ++shift) {
    bool all = true;
    for (std::size_t i = 0; i < a.size() && all; ++i) all = (a[i] - b[(i + shift) % a.size()]).norm() < tol;
    if (all) return true;
  }
  return false;
}

void ExpectSameFacesAsViSP(const std::string& relative, const std::string& root = VISP_IMAGES_DIR) {
  const std::string path = root + "/" + relative;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const auto ours = homing::models::ReadCao(path);
  ASSERT_TRUE(ours) << ours.error().ToString();
  const auto visp = homing::visp::VispLoadCaoPolygons(path);
  ASSERT_TRUE(visp.error.empty()) << visp.error;
  std::vector<std::vector<Eigen::Vector3d>> visp_faces;
  for (const auto& p : visp.polygons) {
    if (p.size() >= 3) visp_faces.push_back(p);
  }
  // ViSP adds four quadrilaterals per cylinder and one polygon per circle for its
  // visibility test; the faces of the file itself must be the same set.
  ASSERT_EQ(ours->faces.size() + 4 * ours->cylinders.size() + ours->circles.size(), visp_faces.size()) << relative;
  std::vector<bool> used(visp_faces.size(), false);
  for (const auto& f : ours->faces) {
    std::vector<Eigen::Vector3d> pts;
    for (int i : f.points) pts.push_back(ours->points[i]);
    bool matched = false;
    for (std::size_t k = 0; k < visp_faces.size() && !matched; ++k) {
      if (!used[k] && SameCycle(pts, visp_faces[k], 1e-12)) used[k] = matched = true;
    }
    EXPECT_TRUE(matched) << relative << ": face '" << f.name << "' has no twin in ViSP's model";
  }
}

TEST(CaoOracle, CubeLoadsLikeViSP) { ExpectSameFacesAsViSP("mbt/cube.cao"); }
TEST(CaoOracle, CubeAndCylinderLoadsLikeViSP) { ExpectSameFacesAsViSP("mbt/cube_and_cylinder.cao"); }
TEST(CaoOracle, CastleWithIncludesLoadsLikeViSP) { ExpectSameFacesAsViSP("mbt-depth/castel/chateau.cao"); }

TEST(CaoOracle, HomingMockupModelsLoadLikeViSP) {
  for (const char* m : {"mockup_far.cao", "mockup_near.cao", "mockup_detailed.cao", "relay_far.cao", "relay_near.cao",
                        "relay_detailed.cao"}) {
    ExpectSameFacesAsViSP(m, std::string(HOMING_SOURCE_DIR) + "/models/data");
  }
}

}  // namespace
