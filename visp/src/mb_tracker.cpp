#include "homing/visp/mb_tracker.hpp"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpPoseVector.h>
#include <visp3/mbt/vpMbGenericTracker.h>
#include <visp3/me/vpMe.h>

#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <streambuf>

#if defined(VISP_HAVE_MODULE_KLT) && defined(VISP_HAVE_OPENCV)
#include <visp3/klt/vpKltOpencv.h>
#define HOMING_VISP_KLT 1
#endif

namespace homing::visp {
namespace {

// ViSP 3.5's .cao loader prints its counts to std::cout whatever the verbose flag; the
// benchmark's stdout is JSON, so the loader speaks into a null buffer.
class QuietCout {
 public:
  QuietCout() : saved_(std::cout.rdbuf(&null_)) {}
  ~QuietCout() { std::cout.rdbuf(saved_); }
  QuietCout(const QuietCout&) = delete;
  QuietCout& operator=(const QuietCout&) = delete;

 private:
  struct NullBuffer : std::streambuf {
    int overflow(int c) override { return c; }
  } null_;
  std::streambuf* saved_;
};

}  // namespace

struct VispMbTracker::Impl {
  std::unique_ptr<vpMbGenericTracker> tracker;
  vpImage<unsigned char> image;
  vpCameraParameters camera;
  vpHomogeneousMatrix cMo;
  std::string error;

  void Copy(const std::uint8_t* grey, int width, int height, int stride) {
    if (static_cast<int>(image.getWidth()) != width || static_cast<int>(image.getHeight()) != height) {
      image.resize(static_cast<unsigned int>(height), static_cast<unsigned int>(width));
    }
    for (int r = 0; r < height; ++r) std::memcpy(image[r], grey + static_cast<std::ptrdiff_t>(r) * stride, width);
  }

  void Apply(const VispMbSettings& s) {
    vpMe me;
    me.setMaskSize(static_cast<unsigned int>(s.me_mask_size));
    me.setMaskNumber(static_cast<unsigned int>(s.me_mask_number));
    me.setRange(static_cast<unsigned int>(s.me_range));
    me.setThreshold(s.me_threshold);
    me.setMu1(s.me_mu1);
    me.setMu2(s.me_mu2);
    me.setSampleStep(s.me_sample_step);
    if (s.edge) tracker->setMovingEdge(me);
#ifdef HOMING_VISP_KLT
    if (s.klt) {
      vpKltOpencv klt;
      klt.setMaxFeatures(s.klt_max_features);
      klt.setWindowSize(s.klt_window_size);
      klt.setQuality(s.klt_quality);
      klt.setMinDistance(s.klt_min_distance);
      klt.setHarrisFreeParameter(s.klt_harris);
      klt.setBlockSize(s.klt_block_size);
      klt.setPyramidLevels(s.klt_pyramid_levels);
      tracker->setKltOpencv(klt);
      tracker->setKltMaskBorder(static_cast<unsigned int>(s.klt_mask_border));
    }
#endif
    tracker->setAngleAppear(vpMath::rad(s.angle_appear_deg));
    tracker->setAngleDisappear(vpMath::rad(s.angle_disappear_deg));
    tracker->setNearClippingDistance(s.near_clipping_m);
    tracker->setFarClippingDistance(s.far_clipping_m);
    unsigned int clipping = vpPolygon3D::NEAR_CLIPPING | vpPolygon3D::FAR_CLIPPING;
    if (s.fov_clipping) clipping |= vpPolygon3D::FOV_CLIPPING;
    tracker->setClipping(clipping);
    tracker->setScanLineVisibilityTest(s.scanline_visibility);
    tracker->setMaxIter(static_cast<unsigned int>(s.max_iterations));
  }
};

VispMbTracker::VispMbTracker() : impl_(std::make_unique<Impl>()) {}
VispMbTracker::~VispMbTracker() = default;
VispMbTracker::VispMbTracker(VispMbTracker&&) noexcept = default;
VispMbTracker& VispMbTracker::operator=(VispMbTracker&&) noexcept = default;

bool VispMbTracker::Configure(const VispMbSettings& s, const VispPinhole& camera, const std::string& cao_path) {
  try {
    int type = 0;
    if (s.edge) type |= vpMbGenericTracker::EDGE_TRACKER;
#ifdef HOMING_VISP_KLT
    if (s.klt) type |= vpMbGenericTracker::KLT_TRACKER;
#else
    if (s.klt) {
      impl_->error = "this ViSP build has no KLT module";
      return false;
    }
#endif
    impl_->tracker = std::make_unique<vpMbGenericTracker>(1, type);
    impl_->camera.initPersProjWithoutDistortion(camera.px, camera.py, camera.u0, camera.v0);
    impl_->tracker->setCameraParameters(impl_->camera);
    impl_->Apply(s);
    const QuietCout quiet;
    impl_->tracker->loadModel(cao_path, false);
    return true;
  } catch (const std::exception& e) {
    impl_->error = cao_path + ": " + e.what();
    return false;
  }
}

bool VispMbTracker::ConfigureFromXml(bool edge, bool klt, const std::string& xml_path, const std::string& cao_path) {
  try {
    int type = 0;
    if (edge) type |= vpMbGenericTracker::EDGE_TRACKER;
#ifdef HOMING_VISP_KLT
    if (klt) type |= vpMbGenericTracker::KLT_TRACKER;
#endif
    impl_->tracker = std::make_unique<vpMbGenericTracker>(1, type);
    impl_->tracker->loadConfigFile(xml_path, false);
    impl_->tracker->getCameraParameters(impl_->camera);
    const QuietCout quiet;
    impl_->tracker->loadModel(cao_path, false);
    return true;
  } catch (const std::exception& e) {
    impl_->error = xml_path + ": " + e.what();
    return false;
  }
}

VispPinhole VispMbTracker::camera() const {
  return {impl_->camera.get_px(), impl_->camera.get_py(), impl_->camera.get_u0(), impl_->camera.get_v0()};
}

bool VispMbTracker::Initialize(const std::uint8_t* grey, int width, int height, int stride,
                               const Eigen::Matrix4d& cMo) {
  try {
    impl_->Copy(grey, width, height, stride);
    vpHomogeneousMatrix M;
    for (unsigned int r = 0; r < 4; ++r)
      for (unsigned int c = 0; c < 4; ++c) M[r][c] = cMo(r, c);
    impl_->tracker->initFromPose(impl_->image, M);
    impl_->cMo = M;
    return true;
  } catch (const std::exception& e) {
    impl_->error = e.what();
    return false;
  }
}

bool VispMbTracker::Reload(const std::uint8_t* grey, int width, int height, int stride, const VispMbSettings& s,
                           const std::string& cao_path) {
  try {
    impl_->Copy(grey, width, height, stride);
    impl_->Apply(s);
    const QuietCout quiet;
    impl_->tracker->reInitModel(impl_->image, cao_path, impl_->cMo, false);
    return true;
  } catch (const std::exception& e) {
    impl_->error = cao_path + ": " + e.what();
    return false;
  }
}

bool VispMbTracker::Track(const std::uint8_t* grey, int width, int height, int stride) {
  try {
    impl_->Copy(grey, width, height, stride);
    impl_->tracker->track(impl_->image);
    impl_->tracker->getPose(impl_->cMo);
    return true;
  } catch (const std::exception& e) {
    impl_->error = e.what();
    return false;
  }
}

Eigen::Matrix4d VispMbTracker::pose() const {
  Eigen::Matrix4d out;
  for (unsigned int r = 0; r < 4; ++r)
    for (unsigned int c = 0; c < 4; ++c) out(r, c) = impl_->cMo[r][c];
  return out;
}

int VispMbTracker::edge_features() const {
  return impl_->tracker ? static_cast<int>(impl_->tracker->getNbFeaturesEdge()) : 0;
}

const std::string& VispMbTracker::error() const { return impl_->error; }

bool VispReadPosFile(const std::string& path, Eigen::Matrix4d* cMo, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    if (error != nullptr) *error = path + ": cannot open";
    return false;
  }
  vpPoseVector p;
  for (unsigned int i = 0; i < 6; ++i) {
    if (!(in >> p[i])) {
      if (error != nullptr) *error = path + ": line " + std::to_string(i + 1) + ": expected a number";
      return false;
    }
  }
  const vpHomogeneousMatrix M(p);
  for (unsigned int r = 0; r < 4; ++r)
    for (unsigned int c = 0; c < 4; ++c) (*cMo)(r, c) = M[r][c];
  return true;
}

}  // namespace homing::visp
