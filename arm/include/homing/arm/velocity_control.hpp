#pragma once
// Velocity control of a serial chain: a tool (camera) twist to joint velocities through
// the tool Jacobian, damped least squares near singularities (the damping grows as the
// smallest singular value falls below a threshold), joint-limit avoidance (a repulsive
// term in the Jacobian's null space, plus cutting a joint's velocity toward a limit it is
// about to cross), and uniform saturation to the joints' velocity limits (the direction
// of motion is kept); then the integration at the control rate, clamped to the limits.
#include <vector>

#include "homing/arm/serial_chain.hpp"

namespace homing::arm {

struct VelocityControlParams {
  double singular_threshold = 0.02;    // below this smallest singular value damping starts
  double max_damping = 0.05;           // lambda at a singularity
  double limit_margin_fraction = 0.1;  // avoidance acts in the last 10 % of each joint's range
  double avoidance_gain = 0.5;         // rad/s per unit of penetration into that margin
};

struct JointCommand {
  JointVector qdot;
  double damping = 0.0;           // lambda used
  double saturation_scale = 1.0;  // < 1 when the velocity limits scaled the command down
  double min_singular_value = 0.0;
};

// tool_twist: (v, w) of the tool frame in its own frame.
JointCommand ToolTwistToJointVelocities(const SerialChain& chain, const JointVector& q, const core::Twist& tool_twist,
                                        const VelocityControlParams& params = {});

// q + qdot dt, clamped into the joint limits; `clamped` lists the joints that hit one.
JointVector IntegrateJoints(const SerialChain& chain, const JointVector& q, const JointVector& qdot, double dt_s,
                            std::vector<int>* clamped = nullptr);

// Inverse kinematics by damped least squares from q_seed: the tool pose fMt_goal within
// tolerances, inside the joint limits; an error if not reached.
struct InverseKinematicsParams {
  int max_iterations = 200;
  double tolerance_m = 1e-9, tolerance_rad = 1e-9;
};
std::expected<JointVector, std::string> InverseKinematics(const SerialChain& chain, const core::SE3& fMt_goal,
                                                          const JointVector& q_seed,
                                                          const InverseKinematicsParams& params = {});
// The same from each seed; of the solutions, the one farthest from the joint limits
// (JointLimitMargin): an arm reaches one pose in several configurations, and the one
// chosen is where it starts moving. An error only if no seed leads to a solution.
std::expected<JointVector, std::string> InverseKinematics(const SerialChain& chain, const core::SE3& fMt_goal,
                                                          const std::vector<JointVector>& q_seeds,
                                                          const InverseKinematicsParams& params = {});

// The smallest distance of any joint of q to one of its limits, as a fraction of that
// joint's range: 0.5 with every joint mid-range, 0 on a limit, negative beyond one.
double JointLimitMargin(const SerialChain& chain, const JointVector& q);

}  // namespace homing::arm
