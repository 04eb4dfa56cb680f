#pragma once
// The ViSP side of the oracle tests, compiled as C++17 (ViSP 3.5's headers do not
// build as C++20+). Only std and Eigen types cross this boundary.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace homing::visp {

enum class VispEstimator { kTukey, kHuber, kCauchy };

// vpRobust::MEstimator on the residuals, with vpRobust::setMinMedianAbsoluteDeviation.
std::vector<double> VispRobustWeights(const std::vector<double>& residuals, VispEstimator estimator, double mad_min,
                                      double* mad_out);

struct VispCamera {
  bool ok = false;
  std::string error;
  int width = 0, height = 0;
  double px = 0, py = 0, u0 = 0, v0 = 0, kud = 0, kdu = 0;
  bool has_distortion = false;
};

// vpXmlParserCamera::parse with the model with or without distortion.
VispCamera VispLoadCameraXml(const std::string& path, const std::string& name, bool with_distortion);
// vpXmlParserCamera::save of a camera with distortion (kud, kdu).
bool VispSaveCameraXml(const std::string& path, const std::string& name, const VispCamera& camera);
// vpMeterPixelConversion::convertPoint (normalised -> pixel) with the camera's model.
Eigen::Vector2d VispMeterToPixel(const VispCamera& camera, double x, double y);

// Loads a .cao file with vpMbEdgeTracker::loadModel and returns every polygon ViSP
// builds (faces, and 2-point polygons for lines), each as its 3D points in the object
// frame. Empty with `error` set if ViSP throws.
struct VispCaoPolygons {
  std::vector<std::vector<Eigen::Vector3d>> polygons;
  std::string error;
};
VispCaoPolygons VispLoadCaoPolygons(const std::string& path);

// vpViper850 with the camera at eMc: get_fMc(q), get_eJe(q), get_fJe(q).
struct VispViperKinematics {
  Eigen::Matrix4d fMc, fMe;
  Eigen::Matrix<double, 6, 6> eJe, fJe;
  Eigen::Matrix<double, 6, 1> q_min, q_max;
};
VispViperKinematics VispViper850(const Eigen::Matrix<double, 6, 1>& q, const Eigen::Matrix4d& eMc);

// vpServo (EYEINHAND_CAMERA, CURRENT interaction matrix, PSEUDO_INVERSE) with constant
// gain lambda on seed 004's 2 1/2 D features: vpFeaturePoint of target_o (current and
// desired), vpFeatureThetaU(cdRc) with selectTUz(), vpFeatureTranslation(cdMc).
// kind: 0 = 2 1/2 D, 1 = PBVS (translation cdMc + full theta-u cdRc), 2 = IBVS on points_o.
struct VispServoResult {
  Eigen::MatrixXd L;
  Eigen::VectorXd error, v;
};
VispServoResult VispServo(int kind, const Eigen::Matrix4d& cMo, const Eigen::Matrix4d& cdMo,
                          const std::vector<Eigen::Vector3d>& points_o, double lambda);

}  // namespace homing::visp
