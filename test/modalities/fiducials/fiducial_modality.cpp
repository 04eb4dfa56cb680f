#include "fiducial_modality.hpp"

#include <memory>

#include "homing/core/option_table.hpp"
#include "homing/tracker/modality_registry.hpp"

namespace homing::test_modalities {
namespace {

std::vector<Fiducial>& Measured() {
  static std::vector<Fiducial> fiducials;
  return fiducials;
}
int searches = 0;

struct FiducialParams {
  double sigma_px = 0.5;
  int min_fiducials = 4;
};

const core::OptionTable<FiducialParams>& Fields() {
  static const core::OptionTable<FiducialParams> table = [] {
    core::OptionTable<FiducialParams> t;
    t.Real("sigma_px", &FiducialParams::sigma_px, 0.01, 10.0, "px", "a fiducial's pixel standard deviation");
    t.Integer("min_fiducials", &FiducialParams::min_fiducials, 3, 100, "fiducials", "needed for a tracked frame");
    return t;
  }();
  return table;
}

class FiducialModality final : public tracker::Modality {
 public:
  FiducialModality(FiducialParams params, core::Camera camera) : params_(params), camera_(std::move(camera)) {}

  std::string_view Name() const override { return "fiducials"; }
  void ComputeCorrespondences(const cv::Mat&, const core::SE3&) override {
    ++searches;
    seen_ = Measured();
  }
  void Linearize(const core::SE3& cMo, Eigen::VectorXd& r, tracker::PoseJacobian& J) const override {
    r.resize(2 * seen_.size());
    J.resize(2 * seen_.size(), 6);
    for (std::size_t i = 0; i < seen_.size(); ++i) {
      Eigen::Matrix<double, 3, 6> J_pc;
      const core::Vec3 p_c = cMo.Act(seen_[i].point_o, &J_pc);
      const auto proj = camera_.Project(p_c);
      if (!proj) {
        r.segment<2>(2 * i).setConstant(std::numeric_limits<double>::quiet_NaN());
        J.middleRows<2>(2 * i).setZero();
        continue;
      }
      r.segment<2>(2 * i) = proj->pixel - seen_[i].pixel;
      J.middleRows<2>(2 * i) = proj->J_pixel_point * J_pc;
    }
  }
  const core::MEstimatorParams& Estimator() const override { return estimator_; }
  double StandardDeviation() const override { return params_.sigma_px; }
  int CorrespondenceCount() const override { return 2 * static_cast<int>(seen_.size()); }
  void EndFrame(const cv::Mat&, const core::SE3&) override {}
  void Reset() override { seen_.clear(); }
  tracker::ModalityReport Report() const override {
    const int n = static_cast<int>(seen_.size());
    return {.name = "fiducials",
            .candidates = n,
            .used = n,
            .found_fraction = n > 0 ? 1.0 : 0.0,
            .enough = n >= params_.min_fiducials,
            .anchors_pose = true};
  }

 private:
  FiducialParams params_;
  core::Camera camera_;
  std::vector<Fiducial> seen_;
  core::MEstimatorParams estimator_{core::MEstimator::kTukey, 4.6851, 1.345, 2.3849, 0.5};
};

tracker::ModalityEntry Entry() {
  tracker::ModalityEntry e;
  e.name = "fiducials";
  e.summary = "known fiducial points and their measured pixels (a test modality)";
  e.fields = Fields().Fields();
  e.make = [](const tracker::ModalityBuild& b) -> std::expected<std::unique_ptr<tracker::Modality>, core::InputError> {
    auto params = Fields().Apply(b.options, {}, "fiducials.");
    if (!params) return std::unexpected(params.error());
    return std::make_unique<FiducialModality>(*params, b.camera);
  };
  return e;
}

// The one registration line.
const tracker::ModalityRegistrar kRegistrar{Entry()};

}  // namespace

void SetFiducials(std::vector<Fiducial> fiducials) { Measured() = std::move(fiducials); }
int FiducialSearches() { return searches; }

}  // namespace homing::test_modalities
