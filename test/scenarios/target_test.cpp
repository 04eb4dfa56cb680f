// The "any target": a user's mesh with its own materials (the file's Kd/Ks/Ns, a
// class marked in the scenario), its docking axis and its .cao bands, through every
// rendezvous kind; and the second satellite shipped with homing (the relay, of another
// layout), tracked on its nominal and singular approaches and flown to docking in closed loop.
// Accuracy bounds: seed 004's own results (x, y < 0.08 %, z < 0.5 %, rotation < 2 deg).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "homing/core/stop_request.hpp"
#include "homing/models/satellite_generator.hpp"
#include "homing/scenarios/closed_loop.hpp"
#include "homing/scenarios/exit_codes.hpp"
#include "homing/scenarios/open_loop.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "homing/scenarios/target.hpp"
#include "scenario_config.hpp"

#include "closed_loop_checks.hpp"
#include "test_dir.hpp"

namespace homing::scenarios {
namespace {

const std::string kSource = HOMING_SOURCE_DIR;

template <typename Config>
Config Load(const std::string& relative) {
  auto loaded = LoadScenario(kSource + "/" + relative);
  EXPECT_TRUE(loaded) << loaded.error().ToString();
  return testutil::ConfigOf<Config>(*loaded);
}

const models::Material& MaterialNamed(const models::TriangleMesh& m, const std::string& name) {
  const auto it = std::find_if(m.materials.begin(), m.materials.end(), [&](const auto& x) { return x.name == name; });
  EXPECT_NE(it, m.materials.end()) << name;
  return *it;
}

// The relay's .mtl gives its optics; a material the scenario marks takes that class; the
// docking axis +x of the file becomes +z, so the wing's tip is the largest z.
TEST(Target, AUserMeshKeepsItsMaterialsAndIsTurnedOntoItsDockingAxis) {
  TargetSpec spec;
  spec.mesh = kSource + "/models/data/relay_1_50.obj";
  ModelBand band;
  band.cao = kSource + "/models/data/relay_far.cao";
  spec.models.push_back(band);
  spec.material_classes["white_sensor"] = models::MaterialClass::kMli;
  auto target = LoadTarget(spec);
  ASSERT_TRUE(target) << target.error().ToString();
  EXPECT_EQ(target->name, "relay_1_50");
  const models::Material& cells = MaterialNamed(*target->mesh, "solar_cell");
  EXPECT_EQ(cells.material_class, models::MaterialClass::kSolarCell);
  EXPECT_NEAR(cells.albedo, 0.2, 1e-3);  // Kd 0.200 in relay_1_50.mtl
  EXPECT_NEAR(cells.specular, 0.5, 1e-3);
  EXPECT_NEAR(cells.shininess, 120.0, 1e-3);
  EXPECT_EQ(MaterialNamed(*target->mesh, "white_sensor").material_class, models::MaterialClass::kMli);
  TargetSpec unknown = spec;
  unknown.material_classes["no_such_material"] = models::MaterialClass::kMli;
  const auto refused = LoadTarget(unknown);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().ToString().find("no material 'no_such_material'"), std::string::npos);
  // Approach face: bus top 0.018 m + ring 0.006 m.
  EXPECT_NEAR(target->approach_face_z_m, 0.024, 1e-6);

  spec.docking_axis_o = core::Vec3(1, 0, 0);
  auto turned = LoadTarget(spec);
  ASSERT_TRUE(turned) << turned.error().ToString();
  // The wing's outer end: bus half 0.030 + yoke 0.020 + 2 panels 0.055 + gap 0.002.
  EXPECT_NEAR(turned->approach_face_z_m, 0.162, 1e-5);
  EXPECT_NEAR((turned->dMo * core::Vec3(1, 0, 0) - core::Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((turned->dMo * core::Vec3(0, 1, 0) - core::Vec3(0, 1, 0)).norm(), 0.0, 1e-12);  // up kept
  // The .cao points turned with the mesh.
  const models::LineModel& far = turned->c2.front().model;
  double max_z = -1;
  for (const auto& p : far.points) max_z = std::max(max_z, p.z());
  EXPECT_NEAR(max_z, 0.162, 1e-5);
}

// Every frame tracked, none NORMAL while wrong, each error's max within its bound.
void ExpectAccuracy(const nlohmann::json& j, std::size_t frames, double lateral_pct, double range_pct, double rot_deg) {
  std::printf("%s\n", j["error"].dump().c_str());
  EXPECT_EQ(j["tracked_frames"], frames);
  EXPECT_EQ(j["false_confident_frames"], 0);
  EXPECT_LT(j["error"]["x_pct"]["max"].get<double>(), lateral_pct);
  EXPECT_LT(j["error"]["y_pct"]["max"].get<double>(), lateral_pct);
  EXPECT_LT(j["error"]["z_pct"]["max"].get<double>(), range_pct);
  for (const char* r : {"rot_x_deg", "rot_y_deg", "rot_z_deg"})
    EXPECT_LT(j["error"][r]["max"].get<double>(), rot_deg) << r;
}

void ExpectSeedAccuracy(const nlohmann::json& j, std::size_t frames) { ExpectAccuracy(j, frames, 0.08, 0.5, 2.0); }

// The relay's nominal approach, short: the end of the first translation, then the final
// translation through the far -> near switch.
TEST(Target, RelayNominalApproachIsTrackedWithinTheSeedsAccuracy) {
  auto c = Load<OpenLoopConfig>("scenarios/rendezvous/relay_nominal.yaml");
  c.start_distance_m = 0.70;
  c.max_frames = 45;
  auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ExpectSeedAccuracy(nlohmann::json::parse(OpenLoopSummaryJson(*run)), 45);
  c.start_distance_m = c.flyaround_distance_m = 0.46;
  c.approach_angle_deg = 0.0;
  c.final_distance_m = 0.39;
  c.max_frames = 0;
  run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  EXPECT_EQ(run->model_switches, 1);
  EXPECT_EQ(run->frames.back().model, "near");
  ExpectSeedAccuracy(nlohmann::json::parse(OpenLoopSummaryJson(*run)), run->frames.size());
}

// The relay with its wing edge-on to the docking axis (seed 004 IV.C.2's singular case),
// short: the fly-around's last stretch onto the axis, where the wing is a single edge.
TEST(Target, RelaySingularFlyAroundIsTrackedWithinTheSeedsAccuracy) {
  auto c = Load<OpenLoopConfig>("scenarios/rendezvous/relay_singular.yaml");
  c.start_distance_m = c.flyaround_distance_m = 0.62;
  c.approach_angle_deg = 6.0;
  c.max_frames = 60;
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  EXPECT_EQ(run->frames[1].phase, "fly_around");  // frame 0 ends the (empty) first translation
  ExpectSeedAccuracy(nlohmann::json::parse(OpenLoopSummaryJson(*run)), 60);
}

// scenarios/closed_loop/relay.yaml, short (as ClosedLoop.ConvergesThroughTheThreePhases):
// the relay in the lab, tracked by its own bands, flown to within 1 mm and 0.5 deg.
TEST(Target, RelayClosedLoopDocksWithinAMillimetre) {
  auto c = Load<ClosedLoopConfig>("scenarios/closed_loop/relay.yaml");
  c.start_distance_m = 0.70;
  c.approach_angle_deg = 8.0;
  c.final_distance_m = 0.50;
  c.max_speed_space_m_s = 1.0;
  c.max_rotation_deg_s = 10.0;
  c.max_time_s = 60.0;
  const auto run = RunClosedLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  const auto j = nlohmann::json::parse(ClosedLoopSummaryJson(*run));
  std::printf("relay: %s\n", j["final_error"].dump().c_str());
  EXPECT_TRUE(run->converged);
  EXPECT_LT(run->final_t_m, 1e-3);
  EXPECT_LT(run->final_r_deg, 0.5);
  EXPECT_EQ(j["tracked_frames"], j["frames"]);
  EXPECT_EQ(j["false_confident_frames"], 0);
  testutil::ExpectPhasesEndOnConfidentFrames(*run);
}

// Line models from the mesh alone (mesh_only.yaml, short: the start of the approach at 1.56 m,
// where the far band's derived edges must resolve like a hand-made far model, and the end of
// the first translation at 0.70 m): the mock-up given as its mesh only is tracked on every frame
// within seed 004 C2's targets (x, y < 0.04 %, z < 0.25 %, rotation < 1 deg); its bands hold
// derived lines and circles. Before the wing's panels were joined across their gaps and a panel
// gap's two sides dropped, the first 45 frames reached z 0.51 %.
TEST(Target, MockupFromItsMeshAloneIsTrackedWithinTheC2TargetsFarAndNear) {
  auto c = Load<OpenLoopConfig>("scenarios/rendezvous/mesh_only.yaml");
  ASSERT_TRUE(c.target.models.front().cao.empty());
  ASSERT_EQ(c.start_distance_m, 1.56);
  c.max_frames = 45;
  auto world = MakeOpenLoopWorld(c);
  ASSERT_TRUE(world) << world.error().ToString();
  const auto& far = world->target().Levels("C2").front().model;
  EXPECT_GT(far.lines.size(), 20u);
  EXPECT_GE(far.circles.size(), 4u);  // at least the four dish lips
  for (const double start_m : {1.56, 0.70}) {
    c.start_distance_m = start_m;
    const auto run = RunOpenLoop(c);
    ASSERT_TRUE(run) << run.error().ToString();
    ExpectAccuracy(nlohmann::json::parse(OpenLoopSummaryJson(*run)), 45, 0.04, 0.25, 1.0);  // C2's targets
  }
}

// The relay from its mesh alone (relay_mesh_only.yaml, short, far and near as above), within
// the seed's accuracy (the first 45 frames reached z 0.66 % before the joins).
TEST(Target, RelayFromItsMeshAloneIsTrackedWithinTheSeedsAccuracyFarAndNear) {
  auto c = Load<OpenLoopConfig>("scenarios/rendezvous/relay_mesh_only.yaml");
  ASSERT_EQ(c.start_distance_m, 1.56);
  c.max_frames = 45;
  for (const double start_m : {1.56, 0.70}) {
    c.start_distance_m = start_m;
    const auto run = RunOpenLoop(c);
    ASSERT_TRUE(run) << run.error().ToString();
    ExpectSeedAccuracy(nlohmann::json::parse(OpenLoopSummaryJson(*run)), 45);
  }
}

// A generated satellite as the target (a tuning-split seed): its mesh is the generator's, its
// bands derived from the mesh, and the approach's first second is tracked within seed 004's bar.
TEST(Target, AGeneratedSatelliteIsTrackedFromItsMeshAlone) {
  const testutil::TestDir dir("target_generated");
  std::ofstream(dir / "g.yaml") << "kind: open_loop\nmax_frames: 15\ntarget:\n  generate: {seed: 7}\n";
  auto loaded = LoadScenario(dir / "g.yaml");
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  auto c = testutil::ConfigOf<OpenLoopConfig>(*loaded);
  ASSERT_EQ(c.target.generate_seed, 7u);
  ASSERT_EQ(c.target.models.size(), 2u);  // far and near, from the mesh
  auto world = MakeOpenLoopWorld(c);
  ASSERT_TRUE(world) << world.error().ToString();
  EXPECT_EQ(world->target().name, "satellite_7");
  EXPECT_EQ(world->target().mesh->triangles.size(), models::GenerateSatellite(7).mesh.triangles.size());
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ExpectSeedAccuracy(nlohmann::json::parse(OpenLoopSummaryJson(*run)), 15);
}

// Bad target blocks fail at their own field.
TEST(Target, BadTargetFieldsAreRejectedAtTheirLine) {
  const testutil::TestDir dir("target_fields");
  auto write = [&](const std::string& name, const std::string& target) {
    const auto p = dir / name;
    std::ofstream(p) << "kind: open_loop\ntarget:\n" << target;
    return p;
  };
  const std::string relay = kSource + "/models/data/relay_1_50.obj";
  struct Case {
    std::string target, field;
    int line;
  } cases[] = {
      {"  mesh: nowhere.obj\n", "target.mesh", 3},
      {"  mesh: " + relay + "\n", "target.models", 2},  // no .cao bands: at the block that lacks them
      {"  mesh: " + relay + "\n  materials: {solar_cell: glossy}\n", "target.materials.solar_cell", 4},
      {"  mesh: " + relay + "\n  docking_axis: [0, 0, 0]\n", "target.docking_axis", 4},
      {"  models:\n    - {cao: " + kSource + "/models/data/relay_far.cao}\n", "target", 2},  // bands without a mesh
      {"  generate: {seed: 3}\n  mesh: " + relay + "\n", "target.generate", 3},              // both
      {"  generate: {seed: 3, size: 2}\n", "target.generate.size", 3},
  };
  for (const Case& k : cases) {
    const auto loaded = LoadScenario(write("t.yaml", k.target));
    ASSERT_FALSE(loaded) << k.target;
    EXPECT_EQ(loaded.error().field, k.field) << loaded.error().ToString();
    EXPECT_EQ(loaded.error().line, k.line) << loaded.error().ToString();
  }
}

// A stop request (Ctrl-C) while a target loads ends the load between its stages, as an
// interruption (exit 130), not as bad input or a crash.
TEST(Target, AStopRequestEndsTheLoadAsAnInterruption) {
  TargetSpec spec;
  spec.generate_seed = 7;
  spec.models = MeshDerivedBands();
  core::PinholeCamera pinhole;
  pinhole.width_px = 640, pinhole.height_px = 480, pinhole.fx = pinhole.fy = 880.0;
  pinhole.cx = 319.5, pinhole.cy = 239.5;
  const core::Camera camera{pinhole};
  const auto loaded = LoadTarget(spec, &camera);
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  core::RequestStop();
  const auto stopped = LoadTarget(spec, &camera);
  core::ClearStopRequest();
  ASSERT_FALSE(stopped);
  EXPECT_EQ(stopped.error().kind, core::ErrorKind::kInterrupted);
  EXPECT_EQ(ExitCodeFor(stopped.error().kind), kExitInterrupted);
}

}  // namespace
}  // namespace homing::scenarios
