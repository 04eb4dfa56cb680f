#include "homing/visp/template_tracker.hpp"

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/tt/vpTemplateTrackerWarpAffine.h>
#include <visp3/tt/vpTemplateTrackerWarpTranslation.h>
#include <visp3/tt/vpTemplateTrackerZNCCForwardAdditional.h>

#include <cstring>

namespace homing::visp {

struct ZnccTemplateTracker::Impl {
  std::unique_ptr<vpTemplateTrackerWarp> warp;
  std::unique_ptr<vpTemplateTrackerZNCCForwardAdditional> tracker;
  vpImage<unsigned char> image;
  TemplateTrackerSettings settings;
  Eigen::Vector2d centre_px;
  Eigen::Vector2d bias_px = Eigen::Vector2d::Zero();

  void Load(const GreyView& v) {
    image.resize(static_cast<unsigned>(v.height), static_cast<unsigned>(v.width));
    for (int y = 0; y < v.height; ++y) std::memcpy(image[y], v.data + static_cast<std::size_t>(y) * v.stride, v.width);
  }
};

ZnccTemplateTracker::ZnccTemplateTracker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ZnccTemplateTracker::~ZnccTemplateTracker() = default;

std::unique_ptr<ZnccTemplateTracker> ZnccTemplateTracker::Create(const GreyView& first,
                                                                 const Eigen::Vector2d& centre_px,
                                                                 const TemplateTrackerSettings& s, std::string& error) {
  const double h = 0.5 * (s.box_px - 1);
  if (centre_px.x() - h < 1 || centre_px.y() - h < 1 || centre_px.x() + h > first.width - 2 ||
      centre_px.y() + h > first.height - 2) {
    error = "the template leaves the first image";
    return nullptr;
  }
  auto impl = std::make_unique<Impl>();
  impl->settings = s;
  impl->centre_px = centre_px;
  try {
    if (s.affine)
      impl->warp = std::make_unique<vpTemplateTrackerWarpAffine>();
    else
      impl->warp = std::make_unique<vpTemplateTrackerWarpTranslation>();
    impl->tracker = std::make_unique<vpTemplateTrackerZNCCForwardAdditional>(impl->warp.get());
    impl->tracker->setSampling(s.sampling, s.sampling);
    impl->tracker->setIterationMax(static_cast<unsigned>(s.iteration_max));
    impl->tracker->setLambda(s.lambda);
    if (s.pyramid_levels > 1) impl->tracker->setPyramidal(static_cast<unsigned>(s.pyramid_levels), 1);
    impl->Load(first);
    // Two triangles over the square (vpImagePoint takes row i, column j).
    const double u0 = centre_px.x() - h, u1 = centre_px.x() + h, v0 = centre_px.y() - h, v1 = centre_px.y() + h;
    const std::vector<vpImagePoint> corners{vpImagePoint(v0, u0), vpImagePoint(v0, u1), vpImagePoint(v1, u1),
                                            vpImagePoint(v0, u0), vpImagePoint(v1, u1), vpImagePoint(v1, u0)};
    impl->tracker->initFromPoints(impl->image, corners, false);
  } catch (const vpException& e) {
    error = std::string("ViSP threw: ") + e.getMessage();
    return nullptr;
  }
  std::unique_ptr<ZnccTemplateTracker> t(new ZnccTemplateTracker(std::move(impl)));
  // ViSP converges about 0.3 px off on the very image it took the template from (its
  // interpolation and blur conventions): that bias, measured here, is removed from every
  // later centre, in the peer's favour.
  const auto self = t->Track(first);
  if (!self) {
    error = t->error();
    return nullptr;
  }
  t->impl_->bias_px = *self - centre_px;
  return t;
}

std::optional<Eigen::Vector2d> ZnccTemplateTracker::Track(const GreyView& v) {
  Impl& m = *impl_;
  try {
    m.Load(v);
    m.tracker->track(m.image);
    if (m.tracker->getDiverge()) {
      error_ = "ViSP's template tracker diverged";
      return std::nullopt;
    }
    // The designated centre through the warp (x = u first; the zone's getCenter() works
    // on whole pixels).
    vpColVector X1(2), X2(2);
    X1[0] = m.centre_px.x(), X1[1] = m.centre_px.y();
    m.warp->computeDenom(X1, m.tracker->getp());
    m.warp->warpX(X1, X2, m.tracker->getp());
    const vpImagePoint c(X2[1], X2[0]);
    if (!(c.get_u() >= 0 && c.get_v() >= 0 && c.get_u() <= v.width - 1 && c.get_v() <= v.height - 1)) {
      error_ = "the warped template left the image";  // ViSP's ratio of pixels in is not kept by every method
      return std::nullopt;
    }
    return Eigen::Vector2d(c.get_u(), c.get_v()) - m.bias_px;
  } catch (const vpException& e) {
    error_ = std::string("ViSP threw: ") + e.getMessage();
    return std::nullopt;
  }
}

}  // namespace homing::visp
