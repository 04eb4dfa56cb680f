#include "homing/core/svd.hpp"

// The one instantiation of each decomposition (see the header).
template Eigen::JacobiSVD<Eigen::Matrix3d>& Eigen::JacobiSVD<Eigen::Matrix3d>::compute(const Eigen::Matrix3d&,
                                                                                       unsigned int);
template Eigen::JacobiSVD<Eigen::MatrixXd>& Eigen::JacobiSVD<Eigen::MatrixXd>::compute(const Eigen::MatrixXd&,
                                                                                       unsigned int);
