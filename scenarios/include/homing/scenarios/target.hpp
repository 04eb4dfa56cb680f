#pragma once
// The rendezvous target: the built-in mock-up, or any mesh assimp reads with
// its own materials and the user's .cao line models in distance bands, as every
// rendezvous kind's `target:` gives it. The loaded target is expressed in its docking
// frame: the file's frame rotated so +z is the docking axis (the approach trajectories,
// planner and servo all approach along +z), origin kept; poses are of that frame.
#include <expected>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "homing/core/camera.hpp"
#include "homing/core/error.hpp"
#include "homing/core/se3.hpp"
#include "homing/models/mesh.hpp"
#include "homing/scenarios/model_band.hpp"
#include "homing/tracker/model_level.hpp"

namespace homing::scenarios {

struct TargetSpec {
  std::filesystem::path mesh;     // empty: the built-in mock-up (models/data/mockup_1_50.obj)
  double scale = 1.0;             // the file's units to metres
  std::vector<ModelBand> models;  // .cao bands; required with a mesh
  std::map<std::string, models::MaterialClass> material_classes;  // by material name: mli, solar, ...
  core::Vec3 docking_axis_o{0, 0, 1};                             // in the file's frame
  double wing_angle_deg = 0.0;                                    // the built-in mock-up's only

  bool builtin() const { return mesh.empty(); }
  std::expected<void, std::string> Validate() const;
};

struct Target {
  std::string name;                                  // "mockup" or the mesh file's stem
  std::shared_ptr<const models::TriangleMesh> mesh;  // rendered, and the tracker's visibility
  std::vector<tracker::ModelLevel> c1, c2;           // built-in: seed 004 Table I; a file: its bands
  core::SE3 dMo;                                     // the file's frame in the docking frame
  double approach_face_z_m = 0.0;                    // the mesh's largest z in the docking frame

  // The tracker's levels for seed 004's configuration C1 or C2 (a file's target: its bands both ways).
  const std::vector<tracker::ModelLevel>& Levels(const std::string& configuration) const {
    return configuration == "C1" ? c1 : c2;
  }
};

// The file's frame -> docking frame rotation: +z onto the axis, the file's +y kept as near up as it can.
core::SE3 DockingFrame(const core::Vec3& docking_axis_o);
// camera: the tracker's, for the detail of bands derived from the mesh (required by those).
std::expected<Target, core::Error> LoadTarget(const TargetSpec& spec, const core::Camera* camera = nullptr);

// The tracker's levels of .cao bands (S, R, K and modalities of each), their points moved by
// dMo; a band without .cao derives its edges from mesh_d (the mesh in the docking frame) for
// a camera of focal length focal_px (models/mesh_edges.hpp).
std::expected<std::vector<tracker::ModelLevel>, core::Error> ReadModelLevels(
    const std::vector<ModelBand>& bands, const core::SE3& dMo = {}, const models::TriangleMesh* mesh_d = nullptr,
    double focal_px = 0.0);
// Pixels per unit of normalised image coordinate at the image centre along x (axis 0) or y
// (axis 1): fx or fy for a pinhole, the local scale of any other model; 0 where it does not project.
double CentralFocalPx(const core::Camera& camera, int axis = 0);

// A material class by its scenario name (mli, solar, metal, white, black, diffuse).
std::expected<models::MaterialClass, std::string> MaterialClassNamed(const std::string& name);

}  // namespace homing::scenarios
