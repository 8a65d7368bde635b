// Every distinct answer numeric IK (numeric_ik.hpp) finds for one target: one descent from the
// seed, then descents from random joint values within the limits, each answer kept unless an
// earlier one has every joint within kDistinctJointRad (revolute) or kDistinctJointMm
// (prismatic) of it. What arm-ik --all writes for a model without a closed form.
#pragma once

#include <vector>

#include "arm/kinematics/numeric_ik.hpp"

namespace arm {

//! Two answers are the same solution when no revolute joint differs by more than this [rad]
//! (0.1 deg: converged copies of one solution differ by far less, at the default 1e-4 rad
//! tolerance, and distinct IK branches by tens of degrees) ...
inline constexpr double kDistinctJointRad = 0.1 * kPi / 180;
//! ... and no prismatic joint by more than this [mm].
inline constexpr double kDistinctJointMm = 0.1;

//! True when a and b are the same solution (kDistinctJointRad, kDistinctJointMm). Joint values
//! a whole turn apart are distinct: the arm moves differently to them.
bool same_solution(const SerialChain& chain, const ChainVector& a, const ChainVector& b);

//! The distinct answers within the limits, nearest the seed first (least sum of squared joint
//! changes). The starts: the seed, then options.max_restarts random ones (or, with max_restarts
//! -1, as many as options.timeout_ms allows), drawn from options.seed. Every answer meets
//! options.task's tolerances by chain_fk. Empty when the target is out of reach or none converged.
std::vector<ChainVector> numeric_ik_all(const SerialChain& chain, const Eigen::Isometry3d& target,
                                        const ChainVector& seed, const NumericIkOptions& options);

//! The position error [mm] and the task's orientation error [rad] (the frames' rotation angle for
//! the pose, the z axes' angle for the approach, 0 for the position) of the tool at q.
struct TaskError {
    double position_mm = 0;
    double orientation_rad = 0;
};
TaskError task_error(const SerialChain& chain, const ChainVector& q, const Eigen::Isometry3d& target, IkTask task);

}  // namespace arm
