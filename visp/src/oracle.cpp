#include "homing/visp/oracle.hpp"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpRobust.h>
#include <visp3/core/vpXmlParserCamera.h>
#include <visp3/mbt/vpMbEdgeTracker.h>
#include <visp3/robot/vpViper850.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpServo.h>

namespace homing::visp {

std::vector<double> VispRobustWeights(const std::vector<double>& residuals, VispEstimator estimator, double mad_min,
                                      double* mad_out) {
  vpRobust robust;
  robust.setMinMedianAbsoluteDeviation(mad_min);
  vpColVector r(static_cast<unsigned int>(residuals.size())), w;
  for (unsigned int i = 0; i < r.size(); ++i) r[i] = residuals[i];
  const vpRobust::vpRobustEstimatorType type = estimator == VispEstimator::kTukey   ? vpRobust::TUKEY
                                               : estimator == VispEstimator::kHuber ? vpRobust::HUBER
                                                                                    : vpRobust::CAUCHY;
  robust.MEstimator(type, r, w);
  if (mad_out != nullptr) *mad_out = robust.getMedianAbsoluteDeviation();
  return std::vector<double>(w.data, w.data + w.size());
}

VispCamera VispLoadCameraXml(const std::string& path, const std::string& name, bool with_distortion) {
  VispCamera out;
  vpCameraParameters cam;
  vpXmlParserCamera parser;
  const auto model = with_distortion ? vpCameraParameters::perspectiveProjWithDistortion
                                     : vpCameraParameters::perspectiveProjWithoutDistortion;
  if (parser.parse(cam, path, name, model) != vpXmlParserCamera::SEQUENCE_OK) {
    out.error = "vpXmlParserCamera::parse failed";
    return out;
  }
  out.ok = true;
  out.width = static_cast<int>(parser.getWidth());
  out.height = static_cast<int>(parser.getHeight());
  out.px = cam.get_px();
  out.py = cam.get_py();
  out.u0 = cam.get_u0();
  out.v0 = cam.get_v0();
  out.has_distortion = with_distortion;
  out.kud = with_distortion ? cam.get_kud() : 0.0;
  out.kdu = with_distortion ? cam.get_kdu() : 0.0;
  return out;
}

bool VispSaveCameraXml(const std::string& path, const std::string& name, const VispCamera& c) {
  vpCameraParameters cam;
  cam.initPersProjWithDistortion(c.px, c.py, c.u0, c.v0, c.kud, c.kdu);
  vpXmlParserCamera parser;
  return parser.save(cam, path, name, static_cast<unsigned int>(c.width), static_cast<unsigned int>(c.height)) ==
         vpXmlParserCamera::SEQUENCE_OK;
}

Eigen::Vector2d VispMeterToPixel(const VispCamera& c, double x, double y) {
  vpCameraParameters cam;
  if (c.has_distortion) {
    cam.initPersProjWithDistortion(c.px, c.py, c.u0, c.v0, c.kud, c.kdu);
  } else {
    cam.initPersProjWithoutDistortion(c.px, c.py, c.u0, c.v0);
  }
  double u = 0, v = 0;
  vpMeterPixelConversion::convertPoint(cam, x, y, u, v);
  return Eigen::Vector2d(u, v);
}

VispCaoPolygons VispLoadCaoPolygons(const std::string& path) {
  VispCaoPolygons out;
  try {
    vpMbEdgeTracker tracker;
    tracker.loadModel(path);
    vpMbHiddenFaces<vpMbtPolygon>& faces = tracker.getFaces();
    for (unsigned int i = 0; i < faces.size(); ++i) {
      vpMbtPolygon* poly = faces[i];
      std::vector<Eigen::Vector3d> pts;
      for (unsigned int k = 0; k < poly->getNbPoint(); ++k) {
        const vpPoint& p = poly->getPoint(k);
        pts.emplace_back(p.get_oX(), p.get_oY(), p.get_oZ());
      }
      out.polygons.push_back(pts);
    }
  } catch (const vpException& e) {
    out.error = e.getMessage();
  }
  return out;
}

VispViperKinematics VispViper850(const Eigen::Matrix<double, 6, 1>& q, const Eigen::Matrix4d& eMc) {
  vpViper850 robot;
  vpHomogeneousMatrix M;
  for (unsigned int r = 0; r < 4; ++r)
    for (unsigned int c = 0; c < 4; ++c) M[r][c] = eMc(r, c);
  robot.set_eMc(M);
  vpColVector qv(6);
  for (unsigned int i = 0; i < 6; ++i) qv[i] = q[i];
  VispViperKinematics out;
  const vpHomogeneousMatrix fMc = robot.get_fMc(qv);
  vpHomogeneousMatrix fMe;
  robot.get_fMe(qv, fMe);
  vpMatrix eJe, fJe;
  robot.get_eJe(qv, eJe);
  robot.get_fJe(qv, fJe);
  for (unsigned int r = 0; r < 4; ++r)
    for (unsigned int c = 0; c < 4; ++c) out.fMc(r, c) = fMc[r][c], out.fMe(r, c) = fMe[r][c];
  for (unsigned int r = 0; r < 6; ++r)
    for (unsigned int c = 0; c < 6; ++c) out.eJe(r, c) = eJe[r][c], out.fJe(r, c) = fJe[r][c];
  const vpColVector lo = robot.getJointMin(), hi = robot.getJointMax();
  for (unsigned int i = 0; i < 6; ++i) out.q_min[i] = lo[i], out.q_max[i] = hi[i];
  return out;
}

static vpHomogeneousMatrix ToVisp(const Eigen::Matrix4d& M) {
  vpHomogeneousMatrix out;
  for (unsigned int r = 0; r < 4; ++r)
    for (unsigned int c = 0; c < 4; ++c) out[r][c] = M(r, c);
  return out;
}

VispServoResult VispServo(int kind, const Eigen::Matrix4d& cMo_e, const Eigen::Matrix4d& cdMo_e,
                          const std::vector<Eigen::Vector3d>& points_o, double lambda) {
  const vpHomogeneousMatrix cMo = ToVisp(cMo_e), cdMo = ToVisp(cdMo_e);
  const vpHomogeneousMatrix cdMc = cdMo * cMo.inverse();
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  task.setLambda(lambda);
  std::vector<vpFeaturePoint> p(points_o.size()), pd(points_o.size());
  vpFeatureThetaU tu(vpFeatureThetaU::cdRc);
  vpFeatureTranslation t(vpFeatureTranslation::cdMc);
  tu.buildFrom(cdMc);
  t.buildFrom(cdMc);
  if (kind == 0 || kind == 2) {
    for (std::size_t i = 0; i < points_o.size(); ++i) {
      vpPoint P(points_o[i].x(), points_o[i].y(), points_o[i].z());
      P.track(cMo);
      vpFeatureBuilder::create(p[i], P);
      vpPoint Pd(points_o[i].x(), points_o[i].y(), points_o[i].z());
      Pd.track(cdMo);
      vpFeatureBuilder::create(pd[i], Pd);
      task.addFeature(p[i], pd[i]);
    }
  }
  if (kind == 0) {
    task.addFeature(tu, vpFeatureThetaU::selectTUz());
    task.addFeature(t);
  } else if (kind == 1) {
    task.addFeature(t);
    task.addFeature(tu);
  }
  const vpColVector v = task.computeControlLaw();
  const vpMatrix L = task.getInteractionMatrix();
  const vpColVector e = task.getError();
  VispServoResult out;
  out.L.resize(L.getRows(), L.getCols());
  for (unsigned int r = 0; r < L.getRows(); ++r)
    for (unsigned int c = 0; c < L.getCols(); ++c) out.L(r, c) = L[r][c];
  out.error.resize(e.size());
  for (unsigned int i = 0; i < e.size(); ++i) out.error[i] = e[i];
  out.v.resize(v.size());
  for (unsigned int i = 0; i < v.size(); ++i) out.v[i] = v[i];
  return out;
}

}  // namespace homing::visp
