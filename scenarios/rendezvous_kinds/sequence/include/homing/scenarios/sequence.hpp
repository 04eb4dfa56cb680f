#pragma once
// Tracking a recorded image sequence: the user's own lab footage. Frames from a printf
// pattern (`images/frame%04d.png`), a folder (its image files in name order) or a video
// file; a camera file (ViSP camera XML, OpenCV/ROS YAML, ...: core::ReadPinholeCamera);
// one or more .cao line models with their distance bands and S, R, K; the initial pose
// (a ViSP .pos pose vector or a 4x4 matrix file, core::ReadPoseFile); optionally the
// ground truth per frame (a pattern or folder of pose files, or one CSV), and a mesh for
// visibility (else the .cao faces). With ground truth the outputs carry the errors of
// seed 004's measure; without, the same outputs without error columns.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/core/se3.hpp"
#include "homing/scenarios/model_band.hpp"
#include "homing/scenarios/tracker_health_options.hpp"
#include "homing/scenarios/tracking_loop.hpp"

namespace homing::scenarios {

struct SequenceConfig {
  std::string name = "sequence";
  std::string images;  // pattern with a printf integer, a folder, or a video file
  std::filesystem::path camera;
  std::vector<ModelBand> models;
  std::filesystem::path initial_pose;
  core::InitialPoseError initial_error;  // initial_pose perturbed by this
  std::string ground_truth;              // optional: pattern/folder of pose files, or a .csv
  std::filesystem::path mesh;            // optional: a mesh file (assimp) in the object frame
  int first_frame = 0;                   // first index of a pattern
  int max_frames = 0;                    // 0: all
  double rate_hz = 30.0;                 // for the time column
  bool constant_velocity = false;
  int pyramid_levels = 0;
  TrackerHealthOptions health;  // tracker.health, max_lost_updates, reacquire
  // The files as the scenario's check opened them (the run uses them); empty: read at run time.
  std::shared_ptr<const core::Camera> opened_camera;
  std::shared_ptr<const core::SE3> opened_initial_pose;
  std::shared_ptr<const models::TriangleMesh> opened_mesh;

  std::expected<void, core::InputError> Validate() const;
};

struct SequenceRun {
  SequenceConfig config;
  std::vector<FrameRecord> frames;
  int model_switches = 0;
  bool has_ground_truth = false;
};

// Ground-truth poses from a CSV: one row per frame, either 6 numbers (t, theta-u), 12 or
// 16 (a matrix row by row), optionally after a leading frame-index column; a header line
// and '#' comments are skipped.
std::expected<std::vector<core::SE3>, core::InputError> ReadPoseCsv(const std::filesystem::path& path);

std::expected<SequenceRun, core::Error> RunSequence(const SequenceConfig& config,
                                                    const std::filesystem::path& video_path = {});
std::string SequenceSummaryJson(const SequenceRun& run);
std::expected<void, std::string> WriteSequenceOutputs(const SequenceRun& run, const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
