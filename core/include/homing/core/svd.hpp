#pragma once
// Eigen's JacobiSVD for the two shapes homing decomposes, its decomposition compiled once in core
// (src/svd.cpp): 3 x 3 (nearest rotations, Umeyama's point-set fit) and dynamic (the servo's
// interaction matrix, the arm's Jacobian). compute() is among the costliest templates in the build;
// a source that includes this header instead of <Eigen/SVD> links to core's copy of it.
#include <Eigen/Core>
#include <Eigen/SVD>

extern template Eigen::JacobiSVD<Eigen::Matrix3d>& Eigen::JacobiSVD<Eigen::Matrix3d>::compute(const Eigen::Matrix3d&,
                                                                                              unsigned int);
extern template Eigen::JacobiSVD<Eigen::MatrixXd>& Eigen::JacobiSVD<Eigen::MatrixXd>::compute(const Eigen::MatrixXd&,
                                                                                              unsigned int);

namespace homing::core {

using Svd3 = Eigen::JacobiSVD<Eigen::Matrix3d>;
using SvdX = Eigen::JacobiSVD<Eigen::MatrixXd>;

}  // namespace homing::core
